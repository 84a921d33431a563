// Multi-person tracking (thesis 3.5-3.7): one UKF per track on the ground plane, chi-square gating,
// the joint cost l = gamma D_M + alpha c_appearance + beta c_HOG (eq. 3.6) solved by Munkres, and the
// detector-confidence policy with track states. Several sensors feed one tracker in time-stamp order
// (FrameFuser). docs/tracking.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/track/options.h"
#include "rgbd_people/core/track.h"
#include "rgbd_people/track/appearance.h"

namespace rgbd_people::track {

/// Confidence zone of a detection (thesis 3.7).
enum class Zone { Red, Yellow, Green };
const char* toString(Zone zone);

/// The box of a person standing at world (x, y) with the given height, drawn as the detector draws
/// its theoretical box (head top to floor, width half the height), projected with
/// camera_from_world and K. Empty when the person is behind the camera. `distance`, when given,
/// receives the range of the point at 0.8 of the height.
cv::Rect2d personBox(const Pose& camera_from_world, const Intrinsics& K, const Eigen::Vector2d& xy, double height,
                     double* distance = nullptr);
/// True when the box has a positive area and its centre lies inside K's image.
bool boxCentreInImage(const cv::Rect2d& box, const Intrinsics& K);

/// One sensor's detections at one instant, ready for the tracker.
struct TrackerInput {
  DetectionFrame detections;  ///< stamp (s), frame index, sensor id; detections with camera_xyz
  /// T_world_camera of the sensor at `detections.stamp`: world positions are T * camera_xyz.
  Pose world_from_camera = Pose::Identity();
  /// true: use Detection::world_xyz as given instead (world_from_camera still places the view).
  bool positions_in_world = false;
  /// The detector's acceptance thresholds, the base of the confidence zones (image and depth-only).
  double min_confidence = -1.0;
  double min_confidence_depth = 0.5;
  /// The sensor's image (colour intrinsics): a track not associated in this input gets the box of its
  /// predicted position projected into this image; when the box centre falls outside the image the
  /// track is "out of view" for this sensor: its box is empty and it is not marked occluded by this
  /// sensor. Unset: every track counts as in view and keeps its last box.
  std::optional<Intrinsics> view;
};

/// Counters of what the tracker received and did.
struct TrackerStats {
  std::size_t frames = 0;               ///< inputs processed
  std::size_t late_frames = 0;          ///< inputs older than the last processed one (dropped)
  std::size_t invalid_frames = 0;       ///< inputs with a non-finite stamp (dropped)
  std::size_t invalid_detections = 0;   ///< detections with a non-finite position or confidence (dropped)
  std::size_t gaps = 0;                 ///< gaps longer than max_gap between inputs (sensor stopped)
  std::size_t tracks_created = 0;
  std::size_t tracks_deleted = 0;
  std::size_t associations = 0;
};

/// Timing of the last update (milliseconds).
struct TrackerProfile {
  double predict_ms = 0, cost_ms = 0, assign_ms = 0, update_ms = 0, total_ms = 0;
};

class Tracker {
 public:
  /// Throws Error("tracker: <key>: ...") / Error("color_classifier: ...") for invalid options.
  explicit Tracker(const TrackerOptions& options = {}, const ColorClassifierOptions& color = {});
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  /// Replaces the appearance terms (the default is the colour term of options.appearance, weight
  /// options.appearance_weight; "none" has no term). Extra terms (re-identification) are added with
  /// addAppearanceTerm.
  void addAppearanceTerm(std::unique_ptr<AppearanceTerm> term, double weight);
  void clearAppearanceTerms();

  /// Processes one input. Stamps must not go backwards: an input older than the last processed one
  /// is dropped (counted, logged) and the current tracks are returned unchanged. Detections with a
  /// non-finite position or confidence are dropped (logged). An empty input only predicts and ages
  /// the tracks. Returns every live track (new, validated, occluded) and the tracks deleted now.
  TrackFrame update(const TrackerInput& input);
  /// The tracks predicted to `stamp` without detections (does not change the tracker).
  TrackFrame predicted(double stamp) const;

  /// Live tracks as of the last update.
  std::vector<Track> tracks() const;
  const TrackerStats& stats() const;
  const TrackerProfile& profile() const;
  const TrackerOptions& options() const;
  /// Time stamp of the last processed input (NaN before the first).
  double lastStamp() const;
  /// Log sink for warnings (stamps going backwards, NaN detections, sensor gaps); default: none.
  void setLogger(std::function<void(const std::string&)> logger);
  /// Forgets all tracks (ids keep increasing).
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Orders the inputs of several sensors by time stamp within a bounded delay (thesis 3.8: every
/// detector publishes to one tracker). push() returns the inputs that are now at least `max_delay`
/// older than the newest stamp seen, oldest first; an input older than the last released one is
/// late and is dropped (push returns it in `late`).
class FrameFuser {
 public:
  explicit FrameFuser(double max_delay);
  std::vector<TrackerInput> push(TrackerInput input, bool* late = nullptr);
  /// Everything still held, oldest first (end of stream).
  std::vector<TrackerInput> flush();
  std::size_t pending() const { return queue_.size(); }
  std::size_t lateCount() const { return late_; }

 private:
  double max_delay_;
  double newest_;
  double released_;
  std::size_t late_ = 0;
  std::vector<TrackerInput> queue_;
};

}  // namespace rgbd_people::track
