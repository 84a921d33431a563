// Detection + world frame + tracking of one stream.
#include "rgbd_people/config/config.h"
#include "rgbd_people/pipeline/tracking_pipeline.h"

#include <chrono>
#include <set>
#include <string>
#include <cmath>

#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/person_mask.h"

namespace rgbd_people::track {

const char* toString(WorldSource source) {
  switch (source) {
    case WorldSource::Odometry: return "odometry";
    case WorldSource::SensorPose: return "sensor_pose";
    case WorldSource::Ground: return "ground";
  }
  return "?";
}

namespace {
// What tracker.world_frame "auto" means for a frame.
WorldFrameMode resolvedWorldFrame(WorldFrameMode world_frame, const Frame& frame) {
  if (world_frame != WorldFrameMode::Auto) return world_frame;
  return frame.odometry ? WorldFrameMode::Odometry : frame.sensor_pose ? WorldFrameMode::SensorPose : WorldFrameMode::Ground;
}
}  // namespace

std::optional<Pose> worldFromCamera(const Frame& frame, const std::optional<GroundPlane>& ground,
                                    const TrackerOptions& options, WorldSource* used, std::string* problem) {
  const WorldFrameMode mode = resolvedWorldFrame(options.world_frame, frame);
  auto fail = [&](const std::string& why) -> std::optional<Pose> {
    if (problem) *problem = why;
    return std::nullopt;
  };
  if (mode == WorldFrameMode::SensorPose) {
    if (used) *used = WorldSource::SensorPose;
    if (!frame.sensor_pose) return fail("the frame has no sensor pose (tracker.world_frame is sensor_pose)");
    return *frame.sensor_pose;
  }
  if (!ground || !ground->valid()) return fail("no ground plane in this frame");
  const Pose ground_from_camera = ground->groundFromCamera();
  if (mode == WorldFrameMode::Ground) {
    if (used) *used = WorldSource::Ground;
    return ground_from_camera;
  }
  if (mode != WorldFrameMode::Odometry) return fail("unknown tracker.world_frame");
  if (used) *used = WorldSource::Odometry;
  if (!frame.odometry) return fail("the frame has no odometry (tracker.world_frame is odometry)");
  Pose base_from_ground = Pose::Identity();
  base_from_ground.translation() = Eigen::Vector3d(options.mount_forward, 0.0, 0.0);
  base_from_ground.linear() = Eigen::AngleAxisd(options.mount_yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return Pose(*frame.odometry * base_from_ground * ground_from_camera);
}

struct TrackingPipeline::Impl {
  Config config;
  detect::PeopleDetector detector;
  PeopleTracker tracker;
  std::optional<Pose> anchor;  // T_world_odom for the odometry frame
  std::set<std::string> unplaced_reported;  ///< problems already reported with "tracks only predicted"
  bool anchored = false;
  TrackerOptions resolved;     // world_frame "auto" resolved at the first frame, then kept
  std::function<void(const std::string&)> log;
  std::unique_ptr<pose::SkeletonEstimator> skeletons;  // null: skeletons off
  Impl(const Config& c)
      : config(c), detector(c.detector, c.ground), tracker(c), resolved(c.tracker) {}
};

TrackingPipeline::TrackingPipeline(const Config& config) : impl_(std::make_unique<Impl>(config)) {}
TrackingPipeline::~TrackingPipeline() = default;
void TrackingPipeline::enableSkeletons(bool on) {
  if (!on) impl_->skeletons.reset();
  else if (!impl_->skeletons) impl_->skeletons = std::make_unique<pose::SkeletonEstimator>(impl_->config.skeleton);
}
void TrackingPipeline::enableSkeletons(pose::BodyPartForest forest) {
  impl_->skeletons = std::make_unique<pose::SkeletonEstimator>(impl_->config.skeleton, std::move(forest));
}
bool TrackingPipeline::skeletonsEnabled() const { return impl_->skeletons != nullptr; }
pose::SkeletonEstimator* TrackingPipeline::skeletonEstimator() { return impl_->skeletons.get(); }
Tracker& TrackingPipeline::tracker() { return impl_->tracker.tracker(); }
const reid::TrackLinker* TrackingPipeline::linker() const { return impl_->tracker.linker(); }
detect::PeopleDetector& TrackingPipeline::detector() { return impl_->detector; }
void TrackingPipeline::setLogger(std::function<void(const std::string&)> logger) {
  impl_->log = logger;
  impl_->tracker.setLogger(std::move(logger));
}

PipelineResult TrackingPipeline::process(const Frame& frame) {
  Impl& im = *impl_;
  PipelineResult r;
  const auto t0 = std::chrono::steady_clock::now();
  r.detection = im.detector.detect(frame);
  r.detect_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const DetectorOptions& d = im.detector.options();
  trackFrame(frame, r, d.imageThreshold(), d.min_confidence_depth, true);
  return r;
}

PipelineResult TrackingPipeline::processDetections(const Frame& frame, DetectionFrame detections,
                                                   const std::optional<GroundPlane>& ground, double min_confidence,
                                                   double min_confidence_depth) {
  PipelineResult r;
  r.detection.frame = std::move(detections);
  r.detection.ground.plane = ground;
  trackFrame(frame, r, min_confidence, min_confidence_depth, false);
  return r;
}

void TrackingPipeline::trackFrame(const Frame& frame, PipelineResult& r, double min_confidence,
                                  double min_confidence_depth, bool skeletons) {
  Impl& im = *impl_;
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  if (frame.validDepthCount() == 0 && im.log) im.log(frame.source + ": no valid depth in this frame (empty frame)");
  // "auto" picks the world frame once, from the first frame, so that a stream whose odometry comes
  // and goes does not switch frames mid-run.
  im.resolved.world_frame = resolvedWorldFrame(im.resolved.world_frame, frame);
  std::string problem;
  std::optional<Pose> pose = worldFromCamera(frame, r.detection.ground.plane, im.resolved, &r.world_source, &problem);
  if (pose && r.world_source == WorldSource::Odometry) {
    if (!im.anchored) {
      im.anchored = true;
      if (frame.sensor_pose) im.anchor = Pose(*frame.sensor_pose * pose->inverse());
    }
    if (im.anchor) pose = Pose(*im.anchor * *pose);
  }
  if (!pose) {
    // Said once per kind of problem: a run without ground would repeat it every frame
    // (detect::GroundReport, used by the commands, has already named the fix).
    // A frame without ground is the detector's to report (r.detection.ground; detect::GroundReport
    // in the commands and the ROS detector): not said twice.
    if (im.log && r.detection.ground.plane && im.unplaced_reported.insert(problem).second)
      im.log(frame.source + ": " + problem + "; tracks only predicted (not repeated for later frames)");
    // No detections can be placed: the tracker sees an empty frame (tracks age and time out).
    TrackerInput empty;
    empty.detections.frame = frame.index;
    empty.detections.stamp = frame.stamp;
    empty.detections.sensor_id = frame.frame_id;
    r.tracks = im.tracker.update(empty);
    r.track_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return;
  }
  r.world_known = true;
  r.world_from_camera = *pose;
  TrackerInput in;
  in.detections = r.detection.frame;
  in.detections.frame = frame.index;
  in.detections.stamp = frame.stamp;
  in.world_from_camera = *pose;
  in.min_confidence = min_confidence;
  in.min_confidence_depth = min_confidence_depth;
  in.view = frame.hasColor() ? frame.color_intrinsics : frame.depth_intrinsics;
  // The tracker first, then the skeletons (the estimator's state is kept per tracker id), then the
  // re-identification, which may replace a new track's id by a lost one's.
  r.tracks = im.tracker.tracker().update(in);
  r.track_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  r.input = std::move(in);
  if (skeletons && im.skeletons) {
    t0 = Clock::now();
    estimateSkeletons(frame, r);
    r.skeleton_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  }
  r.tracks = im.tracker.link(r.tracks, *r.input);
}

void TrackingPipeline::estimateSkeletons(const Frame& frame, PipelineResult& r) {
  Impl& im = *impl_;
  const std::vector<Detection>& dets = r.input->detections.detections;
  const Eigen::Matrix3d camera_from_world = r.world_from_camera.linear().transpose();
  for (Track& t : r.tracks.tracks) {
    if (t.state == TrackState::Deleted) {
      im.skeletons->forget(t.id);
      continue;
    }
    if (!t.visible || t.detection < 0 || std::size_t(t.detection) >= dets.size() || !r.detection.ground.plane) continue;
    const Detection& d = dets[std::size_t(t.detection)];
    const cv::Mat mask = pose::personMask(frame, d, *r.detection.ground.plane, im.config.skeleton);
    const Eigen::Vector3d velocity = camera_from_world * Eigen::Vector3d(t.velocity.x(), t.velocity.y(), 0.0);
    std::optional<Eigen::Vector3d> v;
    if (velocity.allFinite()) v = velocity;
    t.skeleton = im.skeletons->estimate(frame, mask, t.id, v, d.height);
    r.skeletons += t.skeleton.has_value();
  }
}

}  // namespace rgbd_people::track
