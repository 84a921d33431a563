// Options of multi-person tracking (thesis 3.5-3.7): the online colour classifier and the tracker.
//
// Each options struct carries its defaults in its member initialisers, next to a comment naming the
// thesis section or table they come from, and lists its members once more in `visit()` with a dotted
// key, a unit, a one-line description and the source; that list drives YAML config files, --set,
// ROS parameters, `rgbd-people config dump` and docs/parameters.md (config/config.h). `validate()`
// throws Error("<section>", "<key>: <problem and allowed range>").
#pragma once

#include <string>

#include "rgbd_people/core/option_value.h"

namespace rgbd_people {

namespace track {
/// Colour space of the appearance histograms (ColorClassifierOptions::color_space; thesis 3.5, Table 3.7).
enum class ColorSpace { RGB, HSV, Lab, Luv };
}  // namespace track
template <>
struct EnumNames<track::ColorSpace> {
  static constexpr std::pair<track::ColorSpace, const char*> values[] = {{track::ColorSpace::HSV, "hsv"},
                                                                       {track::ColorSpace::RGB, "rgb"},
                                                                       {track::ColorSpace::Lab, "lab"},
                                                                       {track::ColorSpace::Luv, "luv"}};
};

/// The tracker's appearance term (TrackerOptions::appearance; thesis 3.5, 3.9.3).
enum class AppearanceMode {
  Online,         ///< "online": the thesis's online Adaboost colour classifier
  Fixed,          ///< "fixed": the classifier trained once at track creation (thesis 3.9.3)
  Bhattacharyya,  ///< "bhattacharyya": distance of global colour histograms (thesis 3.9.3)
  None,           ///< "none": motion and detector terms only
};
template <>
struct EnumNames<AppearanceMode> {
  static constexpr std::pair<AppearanceMode, const char*> values[] = {{AppearanceMode::Online, "online"},
                                                                      {AppearanceMode::Fixed, "fixed"},
                                                                      {AppearanceMode::Bhattacharyya, "bhattacharyya"},
                                                                      {AppearanceMode::None, "none"}};
};

/// The world frame of the tracks (TrackerOptions::world_frame; thesis 3.9.2).
enum class WorldFrameMode {
  Auto,        ///< "auto": odometry when frames carry it, else the sensor pose, else the ground frame
  Odometry,    ///< "odometry": T_odom_base x the camera mount
  SensorPose,  ///< "sensor_pose": Frame::sensor_pose
  Ground,      ///< "ground": the floor below a static camera
};
template <>
struct EnumNames<WorldFrameMode> {
  static constexpr std::pair<WorldFrameMode, const char*> values[] = {{WorldFrameMode::Auto, "auto"},
                                                                  {WorldFrameMode::Odometry, "odometry"},
                                                                  {WorldFrameMode::SensorPose, "sensor_pose"},
                                                                  {WorldFrameMode::Ground, "ground"}};
};

/// The online colour classifier of each track (thesis 3.5, Table 3.8, Fig. 3.18g).
struct ColorClassifierOptions {
  /// Colour space of the histogram: "hsv" (Table 3.8, Table 3.7), "rgb", "lab", "luv".
  track::ColorSpace color_space = track::ColorSpace::HSV;
  /// Histogram bins per channel (thesis 3.5: 16).
  int bins = 16;
  /// Pool of weak classifiers: random axis-aligned parallelepipeds in the histogram (thesis 3.9.3: 250).
  int weak_classifiers = 250;
  /// Selectors of the online Adaboost strong classifier (thesis Fig. 3.18g, Table 3.8: 50).
  int selectors = 50;
  /// Largest number of colour samples per detection used for its histogram (project choice: speed).
  int max_samples = 400;
  /// Weak classifiers replaced per update: the worst ones of the pool (Grabner & Bischof 2006 online
  /// boosting; project choice: 1 per selector-update round).
  int replace_per_update = 1;

  template <class V>
  void visit(V& v) {
    v("color_space", color_space, "-", "colour histogram space: hsv | rgb | lab | luv", "thesis 3.5, Table 3.7/3.8 (hsv)");
    v("bins", bins, "-", "histogram bins per channel", "thesis 3.5 (16)");
    v("weak_classifiers", weak_classifiers, "-", "pool of random parallelepiped weak classifiers", "thesis 3.9.3 (250)");
    v("selectors", selectors, "-", "selectors of the online Adaboost classifier", "thesis Fig. 3.18g, Table 3.8 (50)");
    v("max_samples", max_samples, "points", "colour samples per detection used for its histogram", "project choice");
    v("replace_per_update", replace_per_update, "-", "worst weak classifiers replaced by new random ones per update", "Grabner & Bischof 2006 (online boosting)");
  }
  /// Throws Error("color_classifier: <key>: ...") (defined in src/track/color_classifier.cpp).
  void validate() const;
};

/// Multi-person tracking (thesis 3.5-3.7, Table 3.8; OpenPTrack's tracker defaults where the thesis
/// gives no value). States and transitions: docs/tracking.md.
struct TrackerOptions {
  /// Weights of the joint log-likelihood l = gamma D_M + alpha c_online + beta c_HOG (eq. 3.6, Table 3.8).
  double motion_weight = 0.5;       ///< gamma (Table 3.8: 0.5)
  double appearance_weight = 30.0;  ///< alpha (Table 3.8: 30-100)
  double detector_weight = 1.0;     ///< beta (Table 3.8: 1)
  /// Appearance term: "online" (the thesis's online Adaboost colour classifier), "fixed" (the classifier
  /// trained once at track creation, thesis 3.9.3), "bhattacharyya" (distance of global histograms,
  /// thesis 3.9.3), "none".
  AppearanceMode appearance = AppearanceMode::Online;
  /// Chi-square gate probability of the Mahalanobis distance (thesis 3.6; OpenPTrack: 0.99).
  double gate_probability = 0.99;
  /// Measurement = position + the velocity the track would have with this detection (eq. 3.3-3.4);
  /// false: position only.
  bool use_velocity = true;
  /// Process noise: white acceleration variance of the constant-velocity model, (m/s^2)^2.
  double acceleration_variance = 4.0;
  /// Measurement noise of a detection's ground position, m: std = position_std + position_std_z2 * z^2
  /// (Kinect depth error grows with z^2, thesis eq. 2.3).
  double position_std = 0.06;
  double position_std_z2 = 0.006;  ///< m per m^2
  /// Std of the implied velocity measurement = sqrt(2) * position std / dt, floored at this value, m/s.
  double min_velocity_std = 0.3;
  /// Initial velocity std of a new track, m/s (people walk at up to ~1.5 m/s; run faster).
  double initial_velocity_std = 1.0;
  /// Confidence zones (thesis 3.7), as offsets above the detector's threshold: below threshold +
  /// red_offset is red, from threshold + green_offset it is green (initialises tracks), yellow between.
  /// Table 3.8 on PCL's scale: detection < -1.25, initialisation in [-1, -0.5].
  double red_offset = 0.25;
  double green_offset = 0.5;
  /// The same offsets for depth-only detections (shape confidence in [0, 1]).
  double red_offset_depth = 0.1;
  double green_offset_depth = 0.2;
  /// After this many consecutive red associations a track accepts only yellow or green ones (3.7).
  int max_consecutive_red = 5;
  /// A new track becomes validated after this many associations (OpenPTrack: 3)...
  int validation_associations = 3;
  /// ...and is deleted as a false track when it goes this long without one first, s (OpenPTrack sec_before_fake 2.4).
  double new_timeout = 1.0;
  /// A validated track not associated for this long is deleted, s (occluded / out of view until then).
  double occluded_timeout = 3.0;
  /// An occluded track (validated, not associated now) keeps a box predicted from its motion for this
  /// long after its last association, s; later it has no box (not drawn, not written to MOT files,
  /// not evaluated) until it is associated again or deleted (project choice, tuned on ktp-like).
  double occluded_box_time = 0.3;
  /// Tracks are kept this close together at most: an unassociated green detection nearer than this to
  /// an existing track does not start a new one, m (the intimate distance, thesis 3.3.2).
  double min_new_track_distance = 0.3;
  /// World frame: "auto" (odometry when frames carry it, else the sensor pose, else the ground frame),
  /// "odometry" (T_odom_base x camera mount), "sensor_pose" (Frame::sensor_pose), "ground" (static camera).
  WorldFrameMode world_frame = WorldFrameMode::Auto;
  /// Camera mount on the robot base for world_frame odometry: forward offset (m) and yaw (deg); height
  /// and tilt come from the ground plane.
  double mount_forward = 0.0;
  double mount_yaw_deg = 0.0;
  /// Several sensors: frames are processed in time-stamp order once they are this old, s; later ones are dropped.
  double max_delay = 0.1;
  /// A gap between frames longer than this is logged as a stopped sensor, s (tracks are predicted across it).
  double max_gap = 2.0;
  /// Seed of the colour classifiers' random weak classifiers.
  int seed = 1;

  template <class V>
  void visit(V& v) {
    v("motion_weight", motion_weight, "-", "gamma: weight of the Mahalanobis distance", "thesis eq. 3.6, Table 3.8 (0.5)");
    v("appearance_weight", appearance_weight, "-", "alpha: weight of the colour classifier cost", "thesis eq. 3.6, Table 3.8 (30-100)");
    v("detector_weight", detector_weight, "-", "beta: weight of the detector (HOG) cost", "thesis eq. 3.6, Table 3.8 (1)");
    v("appearance", appearance, "-", "online | fixed | bhattacharyya | none", "thesis 3.5, 3.9.3 (ablations)");
    v("gate_probability", gate_probability, "-", "chi-square gate probability of the Mahalanobis distance", "thesis 3.6; OpenPTrack (0.99)");
    v("use_velocity", use_velocity, "-", "measurement includes the implied velocity", "thesis eq. 3.3-3.4, 3.9.4");
    v("acceleration_variance", acceleration_variance, "(m/s^2)^2", "process noise of the constant-velocity model", "project choice (tuned on ktp-like)");
    v("position_std", position_std, "m", "detection position std at the camera", "project choice (thesis eq. 2.3 model)");
    v("position_std_z2", position_std_z2, "m/m^2", "detection position std growth with squared distance", "thesis eq. 2.3 (error ~ z^2); value project choice");
    v("min_velocity_std", min_velocity_std, "m/s", "floor of the implied-velocity measurement std", "project choice");
    v("initial_velocity_std", initial_velocity_std, "m/s", "velocity std of a new track", "project choice");
    v("red_offset", red_offset, "score", "red zone: confidence below detector threshold + this", "thesis 3.7, Table 3.8");
    v("green_offset", green_offset, "score", "green zone (creates tracks): confidence from threshold + this", "thesis 3.7, Table 3.8 ([-1, -0.5] vs -1.25)");
    v("red_offset_depth", red_offset_depth, "-", "red zone offset for depth-only detections", "project choice");
    v("green_offset_depth", green_offset_depth, "-", "green zone offset for depth-only detections", "project choice");
    v("max_consecutive_red", max_consecutive_red, "frames", "consecutive red associations before a yellow one is required", "thesis 3.7");
    v("validation_associations", validation_associations, "-", "associations that validate a new track", "OpenPTrack (detections_to_validate 3)");
    v("new_timeout", new_timeout, "s", "a new track unassociated this long is deleted", "OpenPTrack (sec_before_fake); value project choice");
    v("occluded_timeout", occluded_timeout, "s", "a validated track unassociated this long is deleted", "project choice (tuned on ktp-like)");
    v("occluded_box_time", occluded_box_time, "s", "an occluded track keeps a predicted box this long after its last association", "project choice (tuned on ktp-like)");
    v("min_new_track_distance", min_new_track_distance, "m", "no new track this close to an existing one", "thesis 3.3.2 (intimate distance)");
    v("world_frame", world_frame, "-", "auto | odometry | sensor_pose | ground", "thesis 3.9.2 (odometry)");
    v("mount_forward", mount_forward, "m", "camera offset along the robot's forward axis (world_frame odometry)", "project choice");
    v("mount_yaw_deg", mount_yaw_deg, "deg", "camera yaw on the robot base (world_frame odometry)", "project choice");
    v("max_delay", max_delay, "s", "reordering window for several sensors; later frames are dropped", "thesis 3.8 (multi-sensor); project choice");
    v("max_gap", max_gap, "s", "a longer gap between frames is logged as a stopped sensor", "project choice");
    v("seed", seed, "-", "seed of the colour classifiers' random features", "project choice");
  }
  /// Throws Error("tracker: <key>: ...") (defined in src/track/tracker.cpp).
  void validate() const;
};

}  // namespace rgbd_people
