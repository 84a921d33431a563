// Detection and tracking of one RGB-D stream in one call per frame: the detector (thesis 3.3-3.4),
// the world frame from odometry or sensor poses (thesis 3.9.2), the tracker (3.5-3.7) with the
// re-identification of new tracks against lost ones (reid_track.enabled) and optional skeletons. What
// `rgbd-people track`, `bench track` and the tracking benchmark run. docs/tracking.md.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/config/fwd.h"
#include "rgbd_people/core/track.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/pipeline/people_tracker.h"
#include "rgbd_people/pose/skeleton_estimator.h"
#include "rgbd_people/track/tracker.h"

namespace rgbd_people::track {

/// Where the world frame of a frame came from.
enum class WorldSource { Odometry, SensorPose, Ground };
const char* toString(WorldSource source);

/// T_world_camera of a frame under TrackerOptions::world_frame:
/// - "odometry": Frame::odometry (T_odom_base) x the mount (mount_forward, mount_yaw_deg) x the
///   ground plane's T_ground_camera (camera height and tilt measured from the floor every frame);
/// - "sensor_pose": Frame::sensor_pose;
/// - "ground": T_ground_camera alone (a static camera: the floor below it is the world);
/// - "auto": odometry when the frame has it, else the sensor pose, else ground.
/// `ground` is the detector's plane of this frame. Returns nullopt (with `problem` set) when the
/// chosen source is missing (no odometry / pose / plane).
std::optional<Pose> worldFromCamera(const Frame& frame, const std::optional<GroundPlane>& ground,
                                    const TrackerOptions& options, WorldSource* used = nullptr,
                                    std::string* problem = nullptr);

/// One frame's result.
struct PipelineResult {
  detect::DetectionResult detection;
  TrackFrame tracks;
  bool world_known = false;  ///< false: no pose for this frame; the tracker only predicted
  Pose world_from_camera = Pose::Identity();
  WorldSource world_source = WorldSource::Ground;
  /// What the tracker was given (empty when the frame had no pose): replaying these inputs into
  /// another Tracker reproduces `tracks` without detecting again (parameter studies).
  std::optional<TrackerInput> input;
  double detect_ms = 0, track_ms = 0;
  /// Time of the skeleton estimation of all tracks of this frame (masks included); 0 when off.
  double skeleton_ms = 0;
  /// Tracks given a skeleton in this frame (skeletons enabled).
  int skeletons = 0;
};

class TrackingPipeline {
 public:
  /// Uses config.detector, config.ground, config.tracker, config.color_classifier and, when
  /// config.reid_track.enabled, config.reid_track and config.reid (PeopleTracker). Throws Error for
  /// invalid options.
  explicit TrackingPipeline(const Config& config);
  ~TrackingPipeline();

  /// Detects and tracks one frame. In the odometry world frame the odometry origin is anchored to
  /// the first frame's sensor pose when it has one (so that tracks and a known world agree at the
  /// start; later odometry drift stays in the result), else the odometry frame is the world.
  /// A frame without a usable pose is logged and given to the tracker as an empty frame (tracks are
  /// predicted, age and time out). tracker.world_frame "auto" is resolved at the first frame and kept.
  /// A frame without any valid depth is logged.
  PipelineResult process(const Frame& frame);

  /// The tracking half of process() for the detections of another detector (PCL's people detector in
  /// `bench track`): `detections` placed in the world with the frame's pose (the world frame as in
  /// process(), from `ground` where it needs the floor), kept above `min_confidence` (image scores) /
  /// `min_confidence_depth` (depth-only shape scores), tracked and linked. No skeletons (they need this
  /// pipeline's own detections). result.detection holds `detections` and `ground`.
  PipelineResult processDetections(const Frame& frame, DetectionFrame detections, const std::optional<GroundPlane>& ground,
                                   double min_confidence, double min_confidence_depth);

  /// Skeletons per track (off by default; docs/skeleton.md, "In tracking"): each track associated
  /// with a detection in a frame gets Track::skeleton, estimated by pose::SkeletonEstimator
  /// (config.skeleton) on detect::personMask of its detection, with the track's velocity (camera
  /// frame) and the detection's height; deleted tracks are forgotten by the estimator. Turning it on
  /// loads the model (config.skeleton.model, else the shipped one): throws Error when it cannot be
  /// read. Turning it off drops the estimator and its state.
  void enableSkeletons(bool on);
  /// Skeletons on with a forest already in memory (tests, a model trained in the same run).
  void enableSkeletons(pose::BodyPartForest forest);
  bool skeletonsEnabled() const;
  /// The estimator (nullptr while skeletons are off).
  pose::SkeletonEstimator* skeletonEstimator();

  Tracker& tracker();
  /// The re-identification of lost tracks (nullptr when reid_track.enabled is off).
  const reid::TrackLinker* linker() const;
  detect::PeopleDetector& detector();
  void setLogger(std::function<void(const std::string&)> logger);

 private:
  void estimateSkeletons(const Frame& frame, PipelineResult& result);
  void trackFrame(const Frame& frame, PipelineResult& result, double min_confidence, double min_confidence_depth,
                  bool skeletons);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rgbd_people::track
