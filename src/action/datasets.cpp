// Skeleton action datasets as labelled clips. docs/actions.md, section "Datasets".
#include "rgbd_people/action/datasets.h"

#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::action {

std::vector<ClipFeatures> datasetFeatures(const SkeletonDataset& dataset, const std::string& method,
                                          const ActionOptions& options) {
  std::vector<ClipFeatures> out;
  out.reserve(dataset.clips.size());
  for (const SkeletonClip& clip : dataset.clips) {
    ClipFeatures f = skeletonClipFeatures(clip.frames, method, options, clip.name);
    f.label = clip.label;
    f.subject = clip.subject;
    f.sequence = clip.sequence;
    f.name = clip.name;
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace rgbd_people::action
