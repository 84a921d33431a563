// Options of the synthetic world: the simulated Kinect v1 sensor, its mount and odometry, and the
// simulated skeletal tracker (docs/simulator-sensor.md, docs/simulator-skeleton.md).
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

/// Every parameter of the simulated sensor, mount and odometry. The disparity model (z = 1 / (a raw + b))
/// and the VGA intrinsics are not repeated here: they come from IoOptions (io.disparity_*, io.kinect_*).
struct SensorOptions {
  /// Image size relative to the io.kinect_* VGA intrinsics: 1 VGA, 0.5 QVGA, 0.25 QQVGA (thesis 3.9).
  double resolution_scale = 1.0;
  /// Frame rate, Hz (thesis 2.4.1: 30 fps).
  double frame_rate = 30.0;
  /// Depth range, m: NaN outside. Kinect/OpenNI practical range 0.5-8 m (thesis 2.4.1 quotes 0.8-15 m
  /// for the device; beyond 8 m the 1/8-pixel quantization step exceeds 0.2 m).
  double min_range = 0.5;
  double max_range = 8.0;
  /// Sub-pixel disparity noise before quantization, std in raw units (1 raw = 1/8 px); 0.5 gives
  /// ~4 cm depth std at 5 m (Khoshelham & Elberink 2012, Kinect v1 accuracy study).
  double disparity_noise = 0.5;
  /// Projector-camera baseline used for the shadow band, m (Kinect v1 datasheet: 7.5 cm).
  double baseline = 0.075;
  /// Side of the projector: +1 to the camera's right, so shadows fall left of foreground objects (Kinect v1).
  int projector_side = 1;
  /// Depth jump between neighbours, relative to depth, counted as a discontinuity (project choice).
  double edge_jump = 0.05;
  /// Probability that a pixel next to a discontinuity loses its depth (project choice, Kinect edge dropouts).
  double edge_dropout = 0.5;
  /// Surfaces with Material::ir_reflectivity below this return no depth (thesis 2.4.1: black absorbs IR).
  double ir_threshold = 0.15;
  /// Colour noise std, 8-bit levels (project choice, mild sensor noise).
  double color_noise = 2.0;
  /// Probability per frame of a sudden auto-exposure brightness step (thesis 3.9.4: Kinect auto exposure); 0 = off.
  double exposure_step_probability = 0.0;
  /// Largest relative brightness change of a step (gain drawn in [1 - s, 1 + s]).
  double exposure_step_size = 0.35;
  /// Fraction of the gain error corrected per frame after a step (auto exposure re-converging).
  double exposure_recovery = 0.1;
  /// Camera mount on the robot base (base frame: x forward, y left, z up, origin on the floor).
  double mount_height = 1.1;      ///< m (project choice: a typical mobile-robot mount)
  double mount_forward = 0.0;     ///< m along base x
  double mount_tilt_deg = 0.0;    ///< pitch, positive looking down, degrees
  /// Odometry drift as random walks whose variance grows linearly with the motion (independent of the
  /// frame rate): translation std odom_trans_noise * sqrt(distance), heading std
  /// sqrt(odom_rot_noise^2 |rotation| + odom_heading_noise^2 distance) (wheel odometry, project choice).
  double odom_trans_noise = 0.02;    ///< m/sqrt(m): 2 cm after 1 m
  double odom_rot_noise = 0.03;      ///< rad/sqrt(rad)
  double odom_heading_noise = 0.01;  ///< rad/sqrt(m)
  /// An accelerometer in the camera (Kinect v1, RealSense D435i, Azure Kinect have one): frames
  /// carry the up direction (Frame::up; bags get a sensor_msgs/Imu topic), off by default. Its
  /// error after averaging: a tilt of imu_noise_deg std per frame (project choice: MEMS
  /// accelerometers averaged over 0.2 s are within about 0.5 deg of gravity on a still robot).
  bool imu = false;
  double imu_noise_deg = 0.5;
  /// Seed of the sensor's random generator (determinism by seed).
  int seed = 1;

  template <class V>
  void visit(V& v) {
    v("resolution_scale", resolution_scale, "-", "image size relative to io.kinect_* VGA (1, 0.5 QVGA, 0.25 QQVGA)", "thesis 2.4.1 / 3.9 (QQVGA depth)");
    v("frame_rate", frame_rate, "Hz", "simulated frame rate", "thesis 2.4.1 (30 fps)");
    v("min_range", min_range, "m", "nearest measured depth (NaN below)", "Kinect/OpenNI practical range (thesis 2.4.1: 0.8 m)");
    v("max_range", max_range, "m", "farthest measured depth (NaN beyond)", "Kinect/OpenNI practical range (thesis 2.4.1: 15 m)");
    v("disparity_noise", disparity_noise, "raw (1/8 px)", "sub-pixel disparity noise std before 1/8 px quantization", "Khoshelham & Elberink 2012 (4 cm at 5 m)");
    v("baseline", baseline, "m", "projector-camera baseline for the shadow band", "Kinect v1 datasheet (7.5 cm)");
    v("projector_side", projector_side, "-", "+1 projector right of the camera (shadow left of objects), -1 left", "Kinect v1 layout");
    v("edge_jump", edge_jump, "-", "relative depth jump between neighbours treated as a discontinuity", "project choice");
    v("edge_dropout", edge_dropout, "-", "probability of losing depth next to a discontinuity", "project choice (Kinect edge dropouts)");
    v("ir_threshold", ir_threshold, "-", "IR reflectivity below which no depth is returned", "thesis 2.4.1 (dark surfaces)");
    v("color_noise", color_noise, "levels", "colour noise std", "project choice");
    v("exposure_step_probability", exposure_step_probability, "1/frame", "probability of a sudden auto-exposure step", "thesis 3.9.4 (auto exposure)");
    v("exposure_step_size", exposure_step_size, "-", "largest relative brightness step", "project choice");
    v("exposure_recovery", exposure_recovery, "1/frame", "fraction of the gain error corrected per frame", "project choice");
    v("mount_height", mount_height, "m", "camera height above the robot base (floor)", "project choice (typical mobile-robot mount)");
    v("mount_forward", mount_forward, "m", "camera offset along the robot's forward axis", "project choice");
    v("mount_tilt_deg", mount_tilt_deg, "deg", "camera pitch, positive looking down", "project choice");
    v("odom_trans_noise", odom_trans_noise, "m/sqrt(m)", "odometry translation random walk", "project choice (wheel odometry)");
    v("odom_rot_noise", odom_rot_noise, "rad/sqrt(rad)", "odometry heading random walk per rotation", "project choice (wheel odometry)");
    v("odom_heading_noise", odom_heading_noise, "rad/sqrt(m)", "odometry heading random walk per distance", "project choice (wheel odometry)");
    v("imu", imu, "-", "the camera has an accelerometer: frames carry the up direction", "issue 27 (gravity)");
    v("imu_noise_deg", imu_noise_deg, "deg", "tilt error std of the averaged accelerometer", "project choice (MEMS, 0.2 s average)");
    v("seed", seed, "-", "seed of the sensor's random generator", "project choice");
  }

  /// Throws Error("sim.sensor", "<key>: ...") for an invalid value (defined in src/sim/sensor.cpp).
  void validate() const;
};

/// The simulated depth-based skeletal tracker (Kinect SDK / NiTE-like skeletons of the synthetic world,
/// docs/simulator-skeleton.md). Distances are the depth of the skeleton's root joint (HipCenter / Torso).
struct SimSkeletonOptions {
  /// Per-axis std of a Tracked torso joint's position error at noise_reference_distance, m.
  double position_noise = 0.02;
  double noise_reference_distance = 2.0;  ///< m
  /// Error std grows as (distance / reference)^exponent (project choice: linear).
  double noise_distance_exponent = 1.0;
  /// Error multiplier of hands, wrists, feet and ankles (distal joints are the least accurate).
  double extremity_noise_factor = 2.0;
  /// Error multiplier of Inferred / NotTracked joints (extrapolated from the body).
  double inferred_noise_factor = 3.0;
  /// Correlation time of the first-order autoregressive error, s (30 Hz: 0.15 s -> 0.8 per frame).
  double noise_correlation_time = 0.15;
  /// Per-axis std of the link-orientation jitter at the reference distance, degrees.
  double orientation_noise_deg = 5.0;
  /// Per-axis std of a per-joint position bias, m at the reference distance (scaled like the jitter):
  /// drawn once per acquisition in the person's root frame (it turns with the body), so that frames of
  /// one sequence share it, as the Kinect SDK's per-person, per-pose error; 0 = none (default: the
  /// results measured before it existed stay as they were).
  double bias_noise = 0.0;
  /// Skeleton range of the root joint's depth, m (thesis A.1: Kinect SDK 0.8-4 m).
  double min_range = 0.8;
  double max_range = 4.0;
  /// No skeleton when less of the body is visible (PersonPixels::visibleFraction).
  double min_visible_fraction = 0.4;
  /// No skeleton when fewer joints project inside the image.
  double min_in_view_fraction = 0.5;
  /// Frames without skeleton after a person (re)appears: Kinect20 and Nite15 trackers.
  int acquisition_frames = 5;
  int nite_acquisition_frames = 15;
  /// Nite15: error multiplier of every joint while any joint is not visible (thesis A.2, B.2.2).
  double nite_partial_noise_factor = 2.0;
  /// Kinect20: left/right swapped when the person faces away (thesis A.1); NiTE never flips (A.2).
  bool flip_facing_away = true;
  /// Facing away: angle between the torso's front and the direction to the camera above this, degrees.
  double facing_away_angle_deg = 90.0;
  /// jointVisibility: half side of the pixel neighbourhood, px, and how far in front of the joint an
  /// other surface must be to occlude it, m (larger than the body's half-depth at a joint).
  int visibility_radius_px = 2;
  double occlusion_margin = 0.2;

  template <class V>
  void visit(V& v) {
    v("position_noise", position_noise, "m", "per-axis joint position error std of a tracked torso joint at the reference distance", "Kinect v1 skeleton accuracy literature (a few cm at 2 m); value project choice");
    v("noise_reference_distance", noise_reference_distance, "m", "distance at which position_noise / orientation_noise_deg apply", "project choice");
    v("noise_distance_exponent", noise_distance_exponent, "-", "error std grows as (distance / reference)^exponent", "project choice (linear)");
    v("extremity_noise_factor", extremity_noise_factor, "-", "error multiplier of hands, wrists, feet, ankles", "Kinect v1 accuracy studies (distal joints worst); value project choice");
    v("inferred_noise_factor", inferred_noise_factor, "-", "error multiplier of Inferred / NotTracked joints", "Kinect SDK joint smoothing white paper (inferred joints noisier); value project choice");
    v("noise_correlation_time", noise_correlation_time, "s", "correlation time of the autoregressive joint error", "project choice");
    v("orientation_noise_deg", orientation_noise_deg, "deg", "per-axis link orientation jitter std at the reference distance", "project choice");
    v("bias_noise", bias_noise, "m", "per-axis std of a per-joint bias drawn once per acquisition (root frame)", "project choice (issue 9: Kinect SDK errors are mostly per-pose bias); 0 = off");
    v("min_range", min_range, "m", "nearest root-joint depth with a skeleton", "thesis A.1 (Kinect SDK 0.8-4 m)");
    v("max_range", max_range, "m", "farthest root-joint depth with a skeleton", "thesis A.1 (Kinect SDK 0.8-4 m)");
    v("min_visible_fraction", min_visible_fraction, "-", "no skeleton below this visible fraction of the body", "project choice (thesis A.1: occlusion)");
    v("min_in_view_fraction", min_in_view_fraction, "-", "no skeleton when fewer joints project inside the image", "project choice (thesis A.1, Fig. A.2a)");
    v("acquisition_frames", acquisition_frames, "frames", "Kinect20: frames without skeleton after (re)appearing", "project choice (a few frames)");
    v("nite_acquisition_frames", nite_acquisition_frames, "frames", "Nite15: frames without skeleton after (re)appearing", "project choice (thesis A.2: NiTE needs motion to detect)");
    v("nite_partial_noise_factor", nite_partial_noise_factor, "-", "Nite15: error multiplier of all joints while some joint is not visible", "thesis A.2 / B.2.2; value project choice");
    v("flip_facing_away", flip_facing_away, "-", "Kinect20: swap left and right when the person faces away", "thesis A.1 (NiTE does not flip, A.2)");
    v("facing_away_angle_deg", facing_away_angle_deg, "deg", "facing away above this angle between torso front and camera direction", "project choice");
    v("visibility_radius_px", visibility_radius_px, "px", "half side of the joint's pixel neighbourhood for occlusion", "project choice");
    v("occlusion_margin", occlusion_margin, "m", "an other surface this much nearer than the joint occludes it", "project choice");
  }

  /// Throws Error("sim_skeleton", "<key>: ...") for an invalid value (defined in src/sim/tracker_skeleton.cpp).
  void validate() const;
};

}  // namespace rgbd_people
