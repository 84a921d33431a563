// Skeleton action datasets as labelled clips (UTKinect-Action3D, MSR Action3D) and their features
// for clip classification. docs/actions.md, section "Datasets".
#pragma once

#include <string>
#include <vector>

#include "rgbd_people/action/sequence.h"
#include "rgbd_people/core/parameters.h"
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

/// Dataset format names accepted by readSkeletonDataset.
const std::vector<std::string>& datasetFormats();

/// UTKinect-Action3D: every labelled segment of every joints_sNN_eMM.txt (frames start..end inclusive,
/// first skeleton of each frame) is a clip; 10 classes (utkinectActions()); subject = NN,
/// sequence = MM. `label_file` as in rgbd_people::readUtkinectDataset. Segments with fewer than 2
/// frames are skipped with a warning. Throws Error(folder, ...) when the folder is missing or no clip is left.
SkeletonDataset readUtkinectClips(const std::string& folder, const std::string& label_file = "actionLabel.txt",
                                  const IoOptions& io = {});

/// MSR Action3D: every aXX_sYY_eZZ_skeleton3D.txt is a clip of action XX (20 classes,
/// msrAction3dActions()), subject YY, sequence ZZ. All-zero frames are dropped; sequences that are
/// all zero (a13_s09_e02 in the full set) or keep fewer than 2 frames are skipped with a warning.
/// Throws Error(folder, ...) when the folder is missing or no clip is left.
SkeletonDataset readMsrAction3dClips(const std::string& folder, const IoOptions& io = {});

/// Reads `folder` in `format` (datasetFormats(); "recording": readRecordingClips in
/// action/recording_clips.h, tracker-like skeletons). Throws Error("action", ...) listing the names for an
/// unknown format.
SkeletonDataset readSkeletonDataset(const std::string& folder, const std::string& format, const IoOptions& io = {});

/// The clips' features for a skeleton method (skeletonClipFeatures), label/subject/sequence/name copied.
std::vector<ClipFeatures> datasetFeatures(const SkeletonDataset& dataset, const std::string& method,
                                          const ActionOptions& options);

}  // namespace rgbd_people::action
