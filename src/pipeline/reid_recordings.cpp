// Re-identification on recordings: person views from the ground truth's masks and skeletons
// (recorded or estimated), their signatures and long-term samples. docs/reid.md, docs/reid-longterm.md.
#include "rgbd_people/config/config.h"
#include "rgbd_people/pipeline/reid_recordings.h"

#include <opencv2/core.hpp>

#include <chrono>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/pose/skeleton_estimator.h"

namespace rgbd_people::reid {

std::size_t recordingViews(const std::string& folder, const std::function<void(const reid::PersonView&)>& view,
                           const Config& config, const std::optional<pose::BodyPartForest>& forest) {
  if (!isRecording(folder)) throw Error(folder, "not a recording folder (no recording.yaml)");
  RecordingSource source(folder);
  if (!source.info().has_groundtruth)
    throw Error(folder, "recording has no ground truth (reid needs person masks and tracker skeletons, e.g. "
                        "from rgbd-people simulate)");
  Frame frame;
  std::size_t views = 0, masks = 0, skeletons = 0;
  reid::PersonView v;
  std::optional<pose::SkeletonEstimator> estimator;
  if (forest) estimator.emplace(config.skeleton, *forest);
  while (source.next(frame)) {
    const FrameTruth* truth = source.truth(std::size_t(frame.index));
    if (!truth) continue;
    bool any_skeleton = false;
    for (const PersonTruth& p : truth->persons)
      any_skeleton = any_skeleton || p.tracker_skeleton.has_value() || estimator.has_value();
    skeletons += any_skeleton;
    if (!any_skeleton || truth->person_mask.empty()) continue;
    ++masks;
    const cv::Mat ids = source.loadTruthImage(truth->person_mask);
    if (ids.type() != CV_16UC1 || ids.size() != frame.depth.size())
      throw Error(folder + "/" + truth->person_mask, "person mask must be a 16-bit single-channel image of the depth size");
    for (const PersonTruth& p : truth->persons) {
      if (!estimator && !p.tracker_skeleton) continue;
      v.frame = frame;
      cv::compare(ids, cv::Scalar(p.id), v.mask, cv::CMP_EQ);
      if (estimator) {
        std::optional<Skeleton> est = estimator->estimate(frame, v.mask, p.id, std::nullopt, p.height);
        if (!est) continue;
        const JointSet set = p.tracker_skeleton ? p.tracker_skeleton->jointSet() : JointSet::Kinect20;
        v.skeleton = set == JointSet::Kinect20 ? *est : est->toJointSet(set);
      } else {
        v.skeleton = *p.tracker_skeleton;
      }
      v.person = p.id;
      v.sequence = p.id;
      view(v);
      ++views;
    }
  }
  if (skeletons == 0) throw Error(folder, "no frame has a tracker skeleton in its ground truth");
  if (masks == 0) throw Error(folder, "no frame with tracker skeletons has a person mask in its ground truth");
  return views;
}

std::vector<LongTermSample> longTermRecordingSamples(const std::string& folder, const Config& config,
                                                             const std::optional<pose::BodyPartForest>& forest,
                                                             bool probe) {
  std::vector<LongTermSample> out;
  const double voxel = 0.5 * config.reid_longterm.model_voxel_m;
  reid::FaceFinder faces(config.reid_face);  // face methods and the Kinect frame selection (4.2.7)
  recordingViews(folder, [&](const reid::PersonView& v) {
    out.push_back(longTermSample(v, voxel, &faces));
    if (probe) out.back().sequence = -1 - v.person;  // another sequence than the gallery's
  }, config, forest);
  return out;
}

RecordingSignatures recordingSignatures(const std::string& folder,
                                        const std::vector<std::unique_ptr<reid::Extractor>>& extractors,
                                        const ReidOptions& filter, const Config& config,
                                        const std::optional<pose::BodyPartForest>& forest) {
  RecordingSignatures out;
  out.sigs.resize(extractors.size());
  out.ms.resize(extractors.size());
  out.views = recordingViews(folder, [&](const reid::PersonView& v) {
    if (!reid::usableView(v, filter)) return;
    ++out.usable;
    for (std::size_t m = 0; m < extractors.size(); ++m) {
      const auto t0 = std::chrono::steady_clock::now();
      out.sigs[m].push_back(extractors[m]->compute(v));
      out.ms[m].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
  }, config, forest);
  if (out.usable == 0)
    throw Error(folder, "none of its " + std::to_string(out.views) +
                            " person views is usable (reid.max_range, reid.border_margin, reid.min_tracked_joints)");
  return out;
}

}  // namespace rgbd_people::reid
