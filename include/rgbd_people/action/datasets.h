// Skeleton action datasets as labelled clips (UTKinect-Action3D, MSR Action3D) and their features
// for clip classification. docs/actions.md, section "Datasets".
#pragma once

#include <string>
#include <vector>

#include "rgbd_people/action/sequence.h"
#include "rgbd_people/action/options.h"
#include "rgbd_people/core/skeleton.h"

namespace rgbd_people::action {

/// One labelled pre-segmented clip of skeletons (one skeleton per frame).
struct SkeletonClip {
  std::vector<Skeleton> frames;
  int label = -1;     ///< index into SkeletonDataset::classes
  int subject = -1;
  int sequence = -1;  ///< execution / repetition number of the source sequence
  std::string name;   ///< e.g. "s01_e01:walk" or "a01_s01_e01"
};

struct SkeletonDataset {
  std::string format;                ///< "utkinect" | "msr-action3d" | "recording"
  std::vector<std::string> classes;  ///< action names, label = index
  std::vector<SkeletonClip> clips;
  std::vector<std::string> warnings; ///< skipped sequences / segments, one line each
};

/// The clips' features for a skeleton method (skeletonClipFeatures), label/subject/sequence/name copied.
std::vector<ClipFeatures> datasetFeatures(const SkeletonDataset& dataset, const std::string& method,
                                          const ActionOptions& options);

}  // namespace rgbd_people::action
