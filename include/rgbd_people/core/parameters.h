// The parameter table: every tunable default of the project, each defined exactly once.
//
// Each component has one plain options struct whose members carry their defaults in their
// initialisers, next to a comment naming the thesis section or table they come from. The struct
// lists its members once more in a `visit()` template, with a dotted key, a one-line description
// and the source; that single list drives YAML loading, `rgbd-people config dump` and the table in
// docs/parameters.md (a test checks the document against the code).
//
// Usage: `template <class V> void visit(V& v) { v("voxel_size", voxel_size, "m", "why", "Table 3.8"); }`
#pragma once

#include <string>
#include <vector>

namespace rgbd_people {

/// Defaults of the I/O layer (readers and writers). Members in the order of docs/parameters.md.
struct IoOptions {
  // Kinect v1 factory intrinsics at VGA (thesis 2.4.1; PCL's people test uses the same values).
  double kinect_fx = 525.0;
  double kinect_fy = 525.0;
  double kinect_cx = 319.5;
  double kinect_cy = 239.5;
  int kinect_width = 640;
  int kinect_height = 480;
  /// Metres per unit of a 16-bit depth image (OpenNI / TUM-style millimetre PNG or TIFF).
  double depth_scale = 0.001;
  /// Nominal frame period of a sequence with no time stamps (Kinect v1 runs at 30 Hz, thesis 2.4.1).
  double default_frame_period = 1.0 / 30.0;
  /// Kinect v1 raw 11-bit disparity to depth: z = 1 / (a * raw + b) (Freiburg RGB-D People dataset,
  /// thesis Table 3.9 data; see ../shared/data/freiburg-rgbd-people/SOURCE.md).
  double disparity_a = -0.0030711016;
  double disparity_b = 3.3309495161;
  /// Raw disparity value that marks a missing measurement (Kinect v1: 2047).
  int disparity_invalid = 2047;

  template <class V>
  void visit(V& v) {
    v("kinect_fx", kinect_fx, "px", "default focal length x for sources without intrinsics", "thesis 2.4.1, Kinect v1");
    v("kinect_fy", kinect_fy, "px", "default focal length y", "thesis 2.4.1, Kinect v1");
    v("kinect_cx", kinect_cx, "px", "default principal point x", "Kinect v1 (PCL people test)");
    v("kinect_cy", kinect_cy, "px", "default principal point y", "Kinect v1 (PCL people test)");
    v("kinect_width", kinect_width, "px", "default image width", "thesis 2.4.1 (640x480)");
    v("kinect_height", kinect_height, "px", "default image height", "thesis 2.4.1 (640x480)");
    v("depth_scale", depth_scale, "m/unit", "metres per unit of 16-bit depth images", "OpenNI / TUM RGB-D convention (mm)");
    v("default_frame_period", default_frame_period, "s", "frame period assumed when a source has no time stamps", "thesis 2.4.1 (30 Hz)");
    v("disparity_a", disparity_a, "1/(m*unit)", "Kinect v1 disparity to depth z = 1/(a*raw+b): a", "Freiburg RGB-D People (thesis Table 3.9 data)");
    v("disparity_b", disparity_b, "1/m", "Kinect v1 disparity to depth: b", "Freiburg RGB-D People (thesis Table 3.9 data)");
    v("disparity_invalid", disparity_invalid, "raw", "raw disparity value meaning no measurement", "Kinect v1 (2047)");
  }
};

/// Defaults of the writers and drawings.
struct OutputOptions {
  /// Frames per second of written MP4 videos when the source has no time stamps (thesis 2.4.1: 30 Hz).
  double video_fps = 30.0;
  /// Pixels per metre of the top-view trajectory plot (thesis Fig. 3.21 style).
  double topview_pixels_per_metre = 80.0;
  /// Margin around the plotted trajectories, metres.
  double topview_margin = 1.0;

  template <class V>
  void visit(V& v) {
    v("video_fps", video_fps, "Hz", "frame rate of written videos when stamps are missing", "thesis 2.4.1 (30 Hz)");
    v("topview_pixels_per_metre", topview_pixels_per_metre, "px/m", "scale of the top-view trajectory plot", "project choice (thesis Fig. 3.21)");
    v("topview_margin", topview_margin, "m", "margin around the plotted trajectories", "project choice");
  }
};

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

/// Ground plane estimation and tracking (thesis 3.3.1: RANSAC + least squares on the voxelized cloud,
/// updated every frame from the previous estimate). Planes are in the camera optical frame.
struct GroundOptions {
  /// "auto": estimate, then track frame to frame; "locked": estimate once, then keep it; "fixed": use
  /// `coefficients`; "points": the plane through the three `points` (thesis 3.8: the user clicks them).
  std::string mode = "auto";
  /// a,b,c,d of a fixed plane (any sign convention, PCL's included), for mode "fixed".
  std::string coefficients;
  /// x1,y1,z1,x2,y2,z2,x3,y3,z3: three floor points in the camera frame, for mode "points".
  std::string points;
  /// RANSAC hypotheses per initialisation (project choice: 99.9 % success at 20 % floor points needs ~860).
  int ransac_iterations = 1000;
  /// Distance of a point to the plane to count as floor, m (project choice: Kinect noise at 5 m ~ 4 cm).
  double inlier_distance = 0.05;
  /// Expected up direction in the camera frame (optical frame: y down, so up is -y).
  double up_x = 0.0;
  double up_y = -1.0;
  double up_z = 0.0;
  /// Largest angle between the floor normal and the expected up, degrees (project choice: camera tilt).
  double max_tilt_deg = 35.0;
  /// Camera height range above the floor, m (project choice: robots and tripods).
  double min_camera_height = 0.3;
  double max_camera_height = 2.5;
  /// Least floor points for a plane to be accepted: absolute and as a fraction of the cloud.
  int min_inliers = 60;
  double min_inlier_fraction = 0.04;
  /// Tracking: points within this distance of the previous plane are refitted, m (thesis 3.3.1).
  double track_band = 0.15;
  /// Tracking: largest change per frame before the estimate is rejected (then re-initialised).
  double max_change_deg = 8.0;
  double max_change_height = 0.15;  ///< m

  template <class V>
  void visit(V& v) {
    v("mode", mode, "-", "auto (estimate + track) | locked (estimate once) | fixed | points", "thesis 3.3.1 / 3.8");
    v("coefficients", coefficients, "-", "a,b,c,d of a fixed ground plane (camera frame), mode fixed", "PCL people app convention");
    v("points", points, "m", "three floor points x1,y1,z1,...,z3 (camera frame), mode points", "thesis 3.8 (ground initialisation)");
    v("ransac_iterations", ransac_iterations, "-", "RANSAC hypotheses per initialisation", "project choice (thesis 3.3.1: RANSAC)");
    v("inlier_distance", inlier_distance, "m", "largest point-plane distance of a floor point", "project choice");
    v("up_x", up_x, "-", "expected up direction in the camera frame, x", "optical frame convention");
    v("up_y", up_y, "-", "expected up direction in the camera frame, y (-1: camera roughly level)", "optical frame convention");
    v("up_z", up_z, "-", "expected up direction in the camera frame, z", "optical frame convention");
    v("max_tilt_deg", max_tilt_deg, "deg", "largest angle between floor normal and expected up", "project choice");
    v("min_camera_height", min_camera_height, "m", "lowest accepted camera height above the floor", "project choice");
    v("max_camera_height", max_camera_height, "m", "highest accepted camera height above the floor", "project choice");
    v("min_inliers", min_inliers, "points", "least floor points of an accepted plane", "project choice");
    v("min_inlier_fraction", min_inlier_fraction, "-", "least floor points as a fraction of the voxelized cloud", "project choice");
    v("track_band", track_band, "m", "points this close to the previous plane are refitted each frame", "thesis 3.3.1 (tracking)");
    v("max_change_deg", max_change_deg, "deg", "largest plane rotation between frames while tracking", "project choice");
    v("max_change_height", max_change_height, "m", "largest camera-height change between frames while tracking", "project choice");
  }
  /// Throws Error("ground: <key>: ...") for a value out of range or an unparsable override.
  void validate() const;
};

/// People detection (thesis 3.3-3.4, Table 3.8; PCL's GroundBasedPeopleDetectionApp defaults where the
/// thesis gives none).
struct DetectorOptions {
  /// Voxel grid size, m (thesis 3.3.1: 0.06; Table 3.8: < 0.1).
  double voxel_size = 0.06;
  /// Person height above the ground, m (PCL people test: 1.3-2.3).
  double min_height = 1.3;
  double max_height = 2.3;
  /// Person width in ground-plane coordinates, m (PCL: 0.1-8).
  double min_width = 0.1;
  double max_width = 8.0;
  /// Euclidean clustering distance as a multiple of the voxel size (PCL: 2 voxels).
  double cluster_tolerance_voxels = 2.0;
  /// Cluster size limits at voxel 0.06 m, scaled by (0.06 / voxel_size)^2 (PCL: 30 / 5000).
  int min_points = 30;
  int max_points = 5000;
  /// Sub-clustering (thesis 3.3.2): heads closer than this in ground coordinates are one person (the
  /// intimate distance, 0.3 m; Table 3.8); also the merge distance of clusters.
  double heads_min_distance = 0.3;
  bool subclustering = true;
  /// Height map of the sub-clustering: "x" (thesis: along the image x axis) or "xz" (the thesis's
  /// proposed extension: a 2D map on the ground plane, separating people one behind the other).
  std::string height_map = "x";
  /// Height-map bin size, m (PCL HeightMap2D: 0.06).
  double height_map_bin = 0.06;
  /// Beyond the thesis: ground cells (voxel-sized columns) holding a point between max_height -
  /// structure_band and max_height are walls, shelves or door frames, not people; their points are
  /// removed before clustering, so that a person touching a wall is separated from it.
  bool remove_tall_structures = true;
  double structure_band = 0.1;  ///< m
  /// People classifier on the image: "opencv" (Dalal-Triggs built into OpenCV, needs no file), "pcl"
  /// (a linear SVM file in PCL's format, `svm_file`) or "none" (depth only).
  std::string classifier = "opencv";
  std::string svm_file;
  /// Confidence thresholds per classifier (thesis Table 3.8: -1.25 on PCL's SVM scale; PCL test -1.5).
  double min_confidence_opencv = -1.0;
  double min_confidence_pcl = -1.5;
  /// Depth-only candidates: confidence is shape-based in [0, 1]; threshold.
  double min_confidence_depth = 0.5;
  /// The person position is the head points' centroid pushed this far along the viewing ray, m (thesis 3.4).
  double head_offset = 0.1;
  /// Use the image: "auto" (when the frame has colour and it is bright enough), "never", "always".
  std::string use_image = "auto";
  /// Mean luminance (0-255) below which "auto" falls back to depth only (OpenPTrack's luminance gate).
  double min_luminance = 20.0;

  template <class V>
  void visit(V& v) {
    v("voxel_size", voxel_size, "m", "voxel grid filter size", "thesis 3.3.1 (0.06), Table 3.8 (< 0.1)");
    v("min_height", min_height, "m", "lowest person height above the ground", "PCL people test (1.3)");
    v("max_height", max_height, "m", "highest person height; taller clusters are removed", "PCL people test (2.3)");
    v("min_width", min_width, "m", "narrowest person", "PCL GroundBasedPeopleDetectionApp (0.1)");
    v("max_width", max_width, "m", "widest candidate", "PCL GroundBasedPeopleDetectionApp (8.0)");
    v("cluster_tolerance_voxels", cluster_tolerance_voxels, "voxels", "Euclidean clustering distance in voxel sizes", "PCL GroundBasedPeopleDetectionApp (2)");
    v("min_points", min_points, "points", "smallest cluster at voxel 0.06 m (scaled with the voxel)", "PCL GroundBasedPeopleDetectionApp (30)");
    v("max_points", max_points, "points", "largest cluster at voxel 0.06 m (scaled with the voxel)", "PCL GroundBasedPeopleDetectionApp (5000)");
    v("heads_min_distance", heads_min_distance, "m", "intimate distance: heads closer are one person; cluster merge distance", "thesis 3.3.2, Table 3.8 (0.3)");
    v("subclustering", subclustering, "-", "head-based sub-clustering of merged groups", "thesis 3.3.2");
    v("height_map", height_map, "-", "sub-clustering height map: x (image x axis) or xz (ground plane)", "thesis 3.3.2 / Fig. 3.9 text");
    v("height_map_bin", height_map_bin, "m", "height-map bin size", "PCL HeightMap2D (0.06)");
    v("remove_tall_structures", remove_tall_structures, "-", "remove ground cells reaching max_height (walls) before clustering", "project choice (beyond the thesis)");
    v("structure_band", structure_band, "m", "a cell with a point within this band below max_height is a tall structure", "project choice");
    v("classifier", classifier, "-", "image classifier: opencv (built-in Dalal-Triggs) | pcl (svm_file) | none", "thesis 3.4");
    v("svm_file", svm_file, "-", "linear SVM in PCL's YAML format, classifier pcl", "PCL (trainedLinearSVMForPeopleDetectionWithHOG.yaml)");
    v("min_confidence_opencv", min_confidence_opencv, "score", "detection threshold on OpenCV's Dalal-Triggs score", "project: below 0.01 FPPF on ktp-still (docs/results.md); OpenCV detect() uses 0");
    v("min_confidence_pcl", min_confidence_pcl, "score", "detection threshold on PCL's SVM score", "PCL people test (-1.5); thesis Table 3.8 (-1.25)");
    v("min_confidence_depth", min_confidence_depth, "-", "threshold on the shape confidence in depth-only mode", "project choice");
    v("head_offset", head_offset, "m", "person position: head centroid pushed along the viewing ray", "thesis 3.4 (0.1)");
    v("use_image", use_image, "-", "auto | never | always: use the colour image for classification", "OpenPTrack (luminance gate)");
    v("min_luminance", min_luminance, "0-255", "mean luminance under which auto mode goes depth-only", "project choice (OpenPTrack gate)");
  }
  /// Throws Error("detector: <key>: ...") for a value out of range.
  void validate() const;
};

/// The online colour classifier of each track (thesis 3.5, Table 3.8, Fig. 3.18g).
struct ColorClassifierOptions {
  /// Colour space of the histogram: "hsv" (Table 3.8, Table 3.7), "rgb", "lab", "luv".
  std::string color_space = "hsv";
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
  std::string appearance = "online";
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
  std::string world_frame = "auto";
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

/// Short-term re-identification: the Skeleton-based Person Signature (thesis 4.1) and its baselines.
struct ReidOptions {
  /// Descriptor at the joints: sift | opponent-sift | surf | orb | brisk | akaze | brief | freak (2D,
  /// thesis 4.1.4; opponent-sift is the project's: SIFT on intensity and the two opponent-colour
  /// channels), pfh | pfhrgb | fpfh | shot | shotrgb (3D, PCL) or a baseline: global-hist |
  /// local-hist | sift-keypoints (thesis 4.1.9). SIFT gave the thesis's best rank-1 (Table 4.1).
  /// Default: opponent-sift, which reaches multi-frame rank-1 100 % on the synthetic suites
  /// (docs/results.md); set "sift" for the thesis's own method.
  std::string method = "opponent-sift";
  /// R of eq. 4.1: metric radius of the descriptor around each joint, m; the pixel radius is
  /// r = f R / z (thesis 4.1.4; the thesis does not state R: project choice, swept in docs/results.md:
  /// with the background masked 0.2-0.3 m is best for SIFT on the synthetic suites).
  double radius_m = 0.3;
  /// R of the 3D descriptors (PFH, FPFH, SHOT and their colour variants): the radius of the
  /// neighbourhood on the person's cloud, m (thesis 4.1.4: a fixed metric radius; PFH's cost grows
  /// with the square of the points inside: project choice).
  double radius_3d_m = 0.10;
  /// z of eq. 4.1: "root" (the hip centre / torso depth, the target's distance) or "joint" (each joint's).
  std::string radius_depth = "root";
  /// Matching: "tj" (Tracked Joints: only joints tracked in the probe frame) or "aj" (All Joints: an
  /// untracked joint takes its tracked mirror's descriptor), thesis 4.1.5.
  std::string matching = "tj";
  /// No Hands and Feet: leave wrists, hands, ankles and feet out of the signature (thesis 4.1.9).
  bool no_hands_feet = false;
  /// 2D descriptors at the joints: pixels off the person's mask take the person's mean grey before
  /// describing, so patches over the silhouette do not describe the background (project extension;
  /// docs/reid-descriptors.md).
  bool mask_background = true;
  /// Which joint of a left/right pair a descriptor belongs to. "viewer": a skeleton whose torso front
  /// (shoulder + hip left axis x up) faces away from the camera is mirrored left/right before the
  /// descriptors are computed, so that "left" is always the joint a person facing the camera has on
  /// the left, as the Kinect SDK / NiTE trackers of the thesis's datasets label them (thesis
  /// Appendix A); descriptors of the same image side then pair up between front and back views.
  /// "skeleton": the skeleton's own sides as given. Project choice: with the project's
  /// side-agnostic estimator (the person's true sides) "skeleton" pairs a back view's left shoulder
  /// with a frontal gallery's left shoulder, patches of mirrored layout (docs/results.md).
  std::string sides = "viewer";
  /// Frames used: those with at least this many tracked joints (Table 4.1 BIWI: all frames, 10-20 tracked;
  /// IAS-Lab: all 15 tracked). 0 = every frame with a skeleton.
  int min_tracked_joints = 0;
  /// Frames with the person farther than this are not used, m (thesis 4.1.9, footnote 5).
  double max_range = 3.5;
  /// Frames with the person cut by the image's left or right border are not used (footnote 5): the
  /// person's mask may come this close to the border, px.
  int border_margin = 2;
  /// Gallery search: "brute", "index" (exact pruned search: a frame stops adding joints once it is
  /// worse than its subject's best so far; the same ranking as brute force, never slower) or "auto"
  /// (index from knn_min_gallery frames). The thesis used FLANN (4.1.9); an approximate kd-tree does
  /// not pay here (docs/reid-gallery-format.md).
  std::string search = "auto";
  int knn_min_gallery = 100;
  /// Bins per channel of the RGB colour histograms of the baselines (thesis 4.1.9 gives none: project choice).
  int hist_bins = 8;
  /// Lowe's ratio of the sift-keypoints baseline (object-recognition matching, thesis 4.1.9).
  double keypoint_ratio = 0.8;

  template <class V>
  void visit(V& v) {
    v("method", method, "-", "descriptor at the joints (sift opponent-sift surf orb brisk akaze brief freak pfh pfhrgb fpfh shot shotrgb) or baseline (global-hist local-hist sift-keypoints)", "thesis 4.1.4, Table 4.1 (sift best)");
    v("radius_m", radius_m, "m", "R of eq. 4.1: metric descriptor radius, r = f R / z pixels", "thesis eq. 4.1; R unstated: project choice (swept, docs/results.md)");
    v("radius_3d_m", radius_3d_m, "m", "R of the 3D descriptors: neighbourhood radius on the person's cloud", "thesis 4.1.4; value: project choice");
    v("radius_depth", radius_depth, "-", "z of eq. 4.1: root (the target's distance) | joint", "thesis eq. 4.1");
    v("matching", matching, "-", "tj (tracked joints of the probe) | aj (all joints, untracked replaced by the tracked mirror)", "thesis 4.1.5");
    v("no_hands_feet", no_hands_feet, "-", "leave wrists, hands, ankles and feet out (NHF)", "thesis 4.1.9");
    v("mask_background", mask_background, "-", "2D descriptors: pixels off the person's mask take the person's mean grey", "project extension (docs/reid-descriptors.md)");
    v("sides", sides, "-", "viewer (skeletons facing away mirrored: the trackers' image-side labels) | skeleton (sides as given)", "thesis Appendix A (trackers' convention); project choice (measured, docs/results.md)");
    v("min_tracked_joints", min_tracked_joints, "joints", "frames with fewer tracked joints are not used (0 = all)", "thesis 4.1.9, Fig. 4.3");
    v("max_range", max_range, "m", "frames with the person farther than this are not used", "thesis 4.1.9, footnote 5");
    v("border_margin", border_margin, "px", "frames with the person's mask this close to the left/right border are not used", "thesis 4.1.9, footnote 5");
    v("search", search, "-", "gallery nearest neighbour: auto | brute | index (exact pruned search)", "thesis 4.1.9 (FLANN); project choice (measured)");
    v("knn_min_gallery", knn_min_gallery, "frames", "auto search uses the pruned index from this gallery size", "project choice (measured)");
    v("hist_bins", hist_bins, "-", "bins per channel of the colour-histogram baselines", "thesis 4.1.9; count: project choice");
    v("keypoint_ratio", keypoint_ratio, "-", "Lowe's ratio of the sift-keypoints baseline", "Lowe 2004; thesis 4.1.9");
  }
  /// Throws Error("reid: <key>: ...") (defined in src/reid/options.cpp).
  void validate() const;
};

/// Re-identification inside tracking (beyond the thesis: its stated future work, 4.3): a new track is
/// compared with the tracks lost recently and takes the id of the one it matches.
struct ReidTrackOptions {
  /// `rgbd-people track` links tracks by default when this is on (or with --reid); the library's
  /// TrackingPipeline does not use it (the linker is a separate stage, docs/tracking.md).
  bool enabled = false;
  /// A new track is decided after this many frames with a usable signature (multi-frame voting, 4.1.8).
  int min_frames = 5;
  /// Lost tracks are candidates for this long, s.
  double max_lost_age = 60.0;
  /// Signatures kept per track in the gallery of lost tracks (the latest ones, every gallery_stride-th frame).
  int gallery_frames = 30;
  int gallery_stride = 3;
  /// Share of the new track's votes the best lost track must get.
  double vote_fraction = 0.6;
  /// Largest mean signature distance accepted, in the method's own units (0 = no limit).
  double max_distance = 0.0;
  /// A lost track whose last position is farther from the new track's first one than
  /// max_speed x the time between them cannot be the same person, m/s.
  double max_speed = 2.5;
  /// A new track that could still be linked (a candidate exists, not decided yet) is reported as New
  /// (held back from the output) for at most this long after its first frame, s, so that a link
  /// does not change a reported id (two ID switches instead of one). 0 = never held.
  double hold_time = 0.0;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, "-", "re-identify new tracks against recently lost ones", "thesis 4.3 (future work); project choice");
    v("min_frames", min_frames, "frames", "usable frames of a new track before it is decided", "thesis 4.1.8 (voting); project choice");
    v("max_lost_age", max_lost_age, "s", "how long a lost track stays a candidate", "project choice");
    v("gallery_frames", gallery_frames, "frames", "signatures kept per track", "project choice");
    v("gallery_stride", gallery_stride, "frames", "one signature kept every this many frames", "project choice");
    v("vote_fraction", vote_fraction, "-", "share of the new track's votes the chosen lost track needs", "project choice");
    v("max_distance", max_distance, "-", "largest mean signature distance accepted (0 = none)", "project choice (calibrated on ktp-like)");
    v("max_speed", max_speed, "m/s", "lost tracks farther than max_speed x elapsed time are not candidates", "project choice");
    v("hold_time", hold_time, "s", "an undecided new track with candidates is held back (reported New) this long at most", "project choice (measured on ktp-like: 0 is best)");
  }
  /// Throws Error("reid_track: <key>: ...") (defined in src/reid/options.cpp).
  void validate() const;
};

/// The project's own skeletal tracker (issue 10, docs/skeleton.md; beyond the thesis, which used the
/// Kinect SDK and NiTE, Appendix A): per-pixel body-part classification of the person's depth pixels
/// with a randomized decision forest on depth-difference features (Shotton et al., CVPR 2011), joint
/// proposals by mean shift, skeleton assembly with bone-length constraints, temporal smoothing and a
/// front/back stage. "Shotton" below is that paper.
struct SkeletonOptions {
  /// Forest model file; empty = the shipped models/skeleton_forest.rgbf (pose::defaultModelPath()).
  std::string model;
  /// The person's depth is resampled so that the focal length is this (the forest was trained at
  /// QVGA Kinect intrinsics; depth-difference offsets are in pixel x metre units), px.
  double focal_px = 262.5;
  /// Classify every stride-th pixel in x and y of the resampled person crop (Shotton: subsampled).
  int stride = 2;
  /// Trees of the model used (0 = all).
  int trees = 0;
  /// Depth given to probes that fall off the person mask or on missing depth (Shotton: a large constant), m.
  double background_depth = 10.0;
  /// Mean shift: Gaussian bandwidth on the world surface, m (Shotton: b_c about 0.065 m).
  double meanshift_bandwidth = 0.065;
  /// Pixels with a class probability below this do not vote for that class's joint (Shotton: lambda_c 0.14).
  double prob_threshold = 0.14;
  /// Modes kept per joint (the assembly picks among them).
  int max_proposals = 3;
  /// A joint whose best mode has less weight than this fraction of the person's median joint weight is
  /// Inferred (predicted from the bones / the previous frame), not Tracked.
  double tracked_min_weight = 0.1;
  /// A bone deviating more than this fraction from the person's expected length rejects the mode.
  double bone_tolerance = 0.3;
  /// Last stage: a bone shorter / longer than these multiples of its expected length (the person's
  /// running median or the standard body of the height) is brought to the nearest bound along its
  /// direction, its end joint (and the limb below it) moved with it and marked Inferred, so that no
  /// output has an impossible pose.
  double min_bone_ratio = 0.6;
  double max_bone_ratio = 1.6;
  /// Temporal smoothing: constant-velocity Kalman filter per joint; innovations farther than the gate
  /// restart the joint, m. 0 disables smoothing.
  double smoothing_gate_m = 0.3;
  double smoothing_process_noise = 2.0;   ///< acceleration std, m/s^2
  double smoothing_measurement_noise = 0.03;  ///< joint measurement std, m
  /// Front/back: frames of consistent evidence needed before the facing hypothesis switches (used only
  /// without side_agnostic).
  int facing_hysteresis = 5;
  /// Side-agnostic proposals: each left/right pair of classes is merged (probabilities summed) before the
  /// mean shift, and the sides are assigned afterwards from the person's heading (the forest's left/right
  /// evidence over all pixels, the walking direction, the previous frames) and the bone lengths.
  bool side_agnostic = true;
  /// Heading evidence: a pixel's left-minus-right probability votes with tanh(lateral offset / this), m.
  double heading_scale_m = 0.08;
  /// Heading evidence of the previous frames kept per frame (30 Hz; dt-scaled), in [0, 1).
  double heading_decay = 0.85;
  /// Weight of the walking direction (people walk forward; speed > 0.3 m/s) in the heading evidence.
  double heading_velocity_weight = 0.3;
  /// A person whose tracked state is older than this is forgotten (a new person then), s.
  double forget_after = 1.0;
  /// Person mask from a detection (detect/person_mask.h): depth pixels inside the detection's box whose
  /// point lies within this horizontal radius of the person's position and above the floor band, m.
  double mask_radius_m = 0.45;
  double mask_floor_band_m = 0.04;

  template <class V>
  void visit(V& v) {
    v("model", model, "-", "forest model file (empty = shipped models/skeleton_forest.rgbf)", "project (issue 10)");
    v("focal_px", focal_px, "px", "depth resampled to this focal length before classification", "Shotton et al. 2011 (QVGA Kinect depth)");
    v("stride", stride, "px", "classify every stride-th pixel of the resampled crop", "Shotton et al. 2011 (subsampling); value project choice (speed)");
    v("trees", trees, "-", "trees of the model used (0 = all)", "Shotton et al. 2011 (3 trees)");
    v("background_depth", background_depth, "m", "depth of probes off the person or on missing depth", "Shotton et al. 2011 (large constant b)");
    v("meanshift_bandwidth", meanshift_bandwidth, "m", "mean-shift bandwidth of the joint proposals", "Shotton et al. 2011 (b_c ~ 0.065 m)");
    v("prob_threshold", prob_threshold, "-", "pixels below this class probability do not vote for the joint", "Shotton et al. 2011 (lambda_c = 0.14)");
    v("max_proposals", max_proposals, "-", "mean-shift modes kept per joint", "project choice");
    v("tracked_min_weight", tracked_min_weight, "-", "joint Tracked when its mode weighs at least this x the median joint weight", "project choice");
    v("bone_tolerance", bone_tolerance, "-", "largest relative bone-length deviation of an accepted mode", "project choice");
    v("min_bone_ratio", min_bone_ratio, "-", "output bones shorter than this x expected are lengthened (end joint Inferred)", "project choice (issue 10: no impossible poses)");
    v("max_bone_ratio", max_bone_ratio, "-", "output bones longer than this x expected are shortened (end joint Inferred)", "project choice (issue 10: no impossible poses)");
    v("smoothing_gate_m", smoothing_gate_m, "m", "per-joint Kalman gate (0 = no smoothing)", "project choice");
    v("smoothing_process_noise", smoothing_process_noise, "m/s^2", "per-joint constant-velocity acceleration std", "project choice");
    v("smoothing_measurement_noise", smoothing_measurement_noise, "m", "per-joint measurement std", "project choice");
    v("facing_hysteresis", facing_hysteresis, "frames", "consistent frames before the front/back hypothesis switches (without side_agnostic)", "project choice");
    v("side_agnostic", side_agnostic, "-", "merge left/right classes before the proposals; sides from the heading and the bones", "project choice (issue 10: forest left/right confusion)");
    v("heading_scale_m", heading_scale_m, "m", "heading evidence: lateral offset scale of a pixel's left-minus-right vote", "project choice");
    v("heading_decay", heading_decay, "-", "heading evidence kept from the previous frame (per 1/30 s)", "project choice");
    v("heading_velocity_weight", heading_velocity_weight, "-", "weight of the walking direction in the heading", "project choice");
    v("forget_after", forget_after, "s", "a person unseen this long starts afresh", "project choice");
    v("mask_radius_m", mask_radius_m, "m", "person mask: horizontal radius around the detection", "project choice");
    v("mask_floor_band_m", mask_floor_band_m, "m", "person mask: points this close to the floor are not the person", "project choice (thesis 3.3.1 ground removal)");
  }
  /// Throws Error("skeleton", "<key>: ...") (defined in src/pose/options.cpp).
  void validate() const;
};

/// Training of the skeletal tracker's forest (`rgbd-people skeleton train`): data generated by the
/// synthetic world from a seed, bounded in time (issue 10: about 30 minutes on this machine).
struct SkeletonTrainOptions {
  int images = 10000;          ///< rendered person crops
  int pixels_per_image = 150;  ///< body pixels sampled per crop and tree (Shotton: 2000 per image)
  int trees = 3;               ///< Shotton: 3
  int max_depth = 20;          ///< Shotton: 20
  int candidate_features = 1000;   ///< features tried per node (Shotton: 2000)
  int candidate_thresholds = 32;   ///< thresholds tried per feature (Shotton: 50)
  double max_offset = 65.0;    ///< largest probe offset, px x m at focal_px (Shotton: 129 at VGA)
  int min_samples_leaf = 100;  ///< a node with fewer pixels becomes a leaf
  double min_gain = 0.01;      ///< a split gaining less entropy (bits) makes a leaf
  double budget_minutes = 30.0;  ///< pixels per tree shrink when the calibration predicts more
  int threads = 2;
  /// Body ids of the training people start here (the evaluation suites use ids below it).
  int first_body_id = 10000;

  template <class V>
  void visit(V& v) {
    v("images", images, "-", "rendered person crops for training", "project choice (budget, issue 10)");
    v("pixels_per_image", pixels_per_image, "-", "body pixels sampled per crop and tree", "Shotton et al. 2011 (2000); project choice (budget)");
    v("trees", trees, "-", "trees of the forest", "Shotton et al. 2011");
    v("max_depth", max_depth, "-", "deepest tree level", "Shotton et al. 2011");
    v("candidate_features", candidate_features, "-", "depth features tried per node", "Shotton et al. 2011 (2000); halved for the budget");
    v("candidate_thresholds", candidate_thresholds, "-", "thresholds tried per feature", "Shotton et al. 2011 (50)");
    v("max_offset", max_offset, "px m", "largest probe offset at focal_px", "Shotton et al. 2011 (129 px m at VGA)");
    v("min_samples_leaf", min_samples_leaf, "-", "nodes with fewer pixels become leaves", "project choice (model size)");
    v("min_gain", min_gain, "bits", "smallest information gain of a split", "project choice");
    v("budget_minutes", budget_minutes, "min", "training time bound; pixels per tree shrink to fit", "issue 10 (about 30 minutes)");
    v("threads", threads, "-", "training threads (the result does not depend on it)", "project choice (2 cores)");
    v("first_body_id", first_body_id, "-", "body ids of training people start here (evaluation uses lower ids)", "project choice");
  }
  /// Throws Error("skeleton_train", "<key>: ...") (defined in src/pose/train_options.cpp).
  void validate() const;
};

/// Action recognition (thesis ch. 5): 3D motion flow on coloured person clouds (5.2.1), the gridded
/// flow descriptors (5.2.2), skeleton descriptors (5.3.1), sequence classification (5.4) and online
/// action detection (beyond the thesis: its stated future work). docs/actions.md.
struct ActionOptions {
  // 3D motion flow (5.2.1)
  double voxel_size = 0.02;     ///< person clouds are voxelized at this size, m (thesis 5.2.1)
  int flow_knn = 50;            ///< K nearest neighbours in XYZ among the source points (thesis 5.2.1)
  double min_speed = 0.3;       ///< flow vectors slower than this are dropped, m/s (thesis 5.2.1)
  double isolated_speed = 0.75; ///< a moving point with no neighbour faster than this is dropped, m/s (5.2.1)
  double isolated_radius = 0.04;///< neighbourhood of that test, m (project choice: 2 voxels)
  // Grid descriptor (5.2.2)
  int grid_x = 4, grid_y = 4, grid_z = 4;
  double grid_width = 2.0;      ///< m, for a person of grid_reference_height (thesis 5.2.2)
  double grid_height = 2.3;
  double grid_depth = 1.8;
  double grid_reference_height = 1.75;
  // Sequence descriptor and classification (5.4)
  int frames = 30;              ///< frames evenly spaced in a clip (thesis 5.4)
  double pca_variance = 0.99;   ///< PCA keeps this share of the variance (thesis 5.4); 0 = no PCA
  std::string classifier = "nn";///< nn (Euclidean nearest neighbour, thesis 5.4) | svm
  std::string method = "sumflow";  ///< descriptor used by default (see docs/actions.md)
  double standard_height = 1.75;   ///< skeleton descriptors are scaled to this height (thesis 5.3.1), m
  bool zscore = false;          ///< z-score each per-frame feature with training-clip statistics (thesis 5.3.1; action eval turns it on for skeleton methods)
  std::string svm_kernel = "linear";  ///< linear | rbf (project choice)
  double svm_c = 1.0;           ///< SVM soft-margin C on standardized features (project choice)
  bool mirror_train = false;    ///< add every training clip mirrored left/right (the other hand) to the training set (project choice)
  bool mirror_test = false;     ///< average the class scores of a clip and of its mirror (project choice)
  int body_levels = 3;          ///< temporal pyramid levels of the body descriptor: 1, 2, 4, ... segments (project choice)
  std::string body_classifier = "svm";  ///< classifier of clip-level skeleton methods (body) in skeletonMethodOptions (project choice)
  double body_pca_variance = 0.0;       ///< PCA of clip-level skeleton methods in skeletonMethodOptions; 0 = none (project choice)
  // Online action detection (beyond the thesis)
  double window_s = 2.0;        ///< sliding window length, s
  double window_step_s = 0.25;  ///< window step, s
  double min_score = 0.0;       ///< below this the window is "no action" (0: the no-action class decides; 0.5 lost 3 points of F1 on UTKinect)
  double min_segment_s = 2.0;   ///< shorter segments are merged into their neighbours, s (UTKinect LOPO: 1.5 / 2.5 worse)
  int smooth_windows = 13;      ///< online detection: per-class scores averaged over this many windows (1 = off; UTKinect LOPO: 9 / 17 worse)
  std::string online_method = "body"; ///< online detection: default descriptor (joints | dP | dO | dTOT | body)
  double train_step_s = 2.0;    ///< online detection: training windows end every this many seconds

  template <class V>
  void visit(V& v) {
    v("voxel_size", voxel_size, "m", "person clouds voxelized at this size", "thesis 5.2.1");
    v("flow_knn", flow_knn, "-", "XYZ nearest neighbours searched before the HSV match", "thesis 5.2.1 (K = 50)");
    v("min_speed", min_speed, "m/s", "flow slower than this is dropped", "thesis 5.2.1");
    v("isolated_speed", isolated_speed, "m/s", "moving points without a neighbour this fast are dropped", "thesis 5.2.1");
    v("isolated_radius", isolated_radius, "m", "neighbourhood of the isolated-point test", "project choice (2 voxels)");
    v("grid_x", grid_x, "-", "grid cells across (x)", "thesis 5.2.2 (4x4x4)");
    v("grid_y", grid_y, "-", "grid cells vertically", "thesis 5.2.2 (4x4x4)");
    v("grid_z", grid_z, "-", "grid cells in depth", "thesis 5.2.2 (4x4x4)");
    v("grid_width", grid_width, "m", "grid width for a person of the reference height", "thesis 5.2.2");
    v("grid_height", grid_height, "m", "grid height for a person of the reference height", "thesis 5.2.2");
    v("grid_depth", grid_depth, "m", "grid depth for a person of the reference height", "thesis 5.2.2");
    v("grid_reference_height", grid_reference_height, "m", "person height the grid sizes refer to", "thesis 5.2.2");
    v("frames", frames, "-", "frames evenly spaced in a clip", "thesis 5.4");
    v("pca_variance", pca_variance, "-", "PCA keeps this share of the variance (0 = no PCA)", "thesis 5.4");
    v("classifier", classifier, "-", "nn | svm", "thesis 5.4 (nearest neighbour)");
    v("method", method, "-", "default descriptor (docs/actions.md)", "thesis 5.5; project choice");
    v("standard_height", standard_height, "m", "skeleton descriptors scaled to this height", "thesis 5.3.1");
    v("zscore", zscore, "-", "z-score per-frame features with training statistics", "thesis 5.3.1");
    v("svm_kernel", svm_kernel, "-", "linear | rbf (one-vs-rest SVMs)", "project choice");
    v("svm_c", svm_c, "-", "SVM soft-margin C on standardized features", "project choice");
    v("mirror_train", mirror_train, "-", "skeleton methods: train also on every clip mirrored left/right", "project choice");
    v("mirror_test", mirror_test, "-", "skeleton methods: average the class scores of a clip and its mirror", "project choice");
    v("body_levels", body_levels, "-", "body descriptor: temporal pyramid levels (1, 2, 4, ... segments)", "project choice");
    v("body_classifier", body_classifier, "-", "clip-level skeleton methods (body): nn | svm", "project choice");
    v("body_pca_variance", body_pca_variance, "-", "clip-level skeleton methods (body): PCA variance share (0 = none)", "project choice");
    v("window_s", window_s, "s", "online detection: sliding window length", "project choice (beyond the thesis)");
    v("window_step_s", window_step_s, "s", "online detection: window step", "project choice");
    v("min_score", min_score, "-", "online detection: windows scoring below this are no action", "project choice (UTKinect leave-one-person-out, docs/actions.md)");
    v("min_segment_s", min_segment_s, "s", "online detection: shorter segments are merged away", "project choice (UTKinect leave-one-person-out)");
    v("smooth_windows", smooth_windows, "-", "online detection: class scores averaged over this many windows (1 = off)", "project choice (UTKinect leave-one-person-out)");
    v("online_method", online_method, "-", "online detection: default descriptor (joints | dP | dO | dTOT | body)", "project choice (UTKinect leave-one-person-out)");
    v("train_step_s", train_step_s, "s", "online detection: training windows end every this many seconds", "project choice");
  }
  /// Throws Error("action", "<key>: ...") (defined in src/action/options.cpp).
  void validate() const;
};

/// Long-term re-identification (thesis 4.2): body segmentation from the skeleton, transformation to
/// a standard pose, Point Cloud Matching, skeleton descriptor and its classifiers
/// (docs/reid-longterm.md).
struct LongTermReidOptions {
  /// Segmentation (4.2.3): a point farther than this from every body link belongs to no part and is
  /// dropped, m (project choice: a limb point lies within its radius, < 0.2 m, of its link).
  double max_link_distance_m = 0.3;
  /// Standard pose (4.2.3, "a typical frontal pose of a person at rest"): arms hanging, turned out
  /// from the vertical by this angle, deg (project choice: keeps the arms off the torso).
  double arm_abduction_deg = 10.0;
  /// Standard pose: legs turned out from the vertical by this angle, deg (project choice).
  double leg_abduction_deg = 0.0;
  /// Standard pose: the ankle-to-foot link points forward and down by this angle, deg (project
  /// choice: the simulator's average body, 0.7 ankle height down over half a foot length forward).
  double foot_pitch_deg = 20.0;
  /// Link orientations Q_c of eq. 4.9: "tracker" (the skeleton's own, computed from the joints when
  /// a joint has none) or "bones" (always computed from the joint positions: bone direction, twist
  /// from the torso; project extension for trackers with unreliable orientations).
  std::string orientations = "tracker";
  /// "tracker": a joint's own orientation is used only when its y axis is within this angle of the
  /// bone (parent -> joint), else it is computed from the joints, deg (project choice: NiTE's hand and
  /// foot orientations are not those of its elbow-hand and knee-foot links).
  double max_orientation_error_deg = 30.0;
  /// Voxel grid of a test cloud before matching, m (4.2.3 "voxel grid filter"; size unstated:
  /// project choice, measured in docs/reid-longterm.md).
  double test_voxel_m = 0.03;
  /// Voxel grid of the body models, m (4.2.3; size unstated: project choice).
  double model_voxel_m = 0.01;
  /// Cell of the models' nearest-neighbour grid, m (project choice, speed only: results are exact).
  double grid_cell_m = 0.02;
  /// ICP refinement (4.2.3, [13]): at most this many iterations ("should converge in few
  /// iterations if the initial alignment is good enough"; PCL's default is 10).
  int icp_max_iterations = 10;
  /// ICP: pairs farther apart than this are not used to estimate the transform, m (project choice).
  double icp_max_correspondence_m = 0.05;
  /// ICP stops when an iteration moves every point by less than this, m (project choice).
  double icp_epsilon_m = 1e-4;
  /// ICP estimates the transform from at most this many test points (evenly spaced in the voxel-
  /// gridded cloud); the fitness uses them all (project choice: speed).
  int icp_max_points = 200;
  /// Fitness (eq. 4.7): a test point farther than this from the model counts this distance, m;
  /// 0 = no bound (project choice: bounds the cost of the nearest-neighbour search and the weight of
  /// outliers; a contained cloud still scores 0).
  double fitness_max_distance_m = 0.1;
  /// Body models (4.2.3, "Creation of Human Body Models"): each body part of a new frame is registered
  /// to the model built so far by a local ICP of at most this many iterations; 0 = no local ICP.
  int model_part_icp_iterations = 5;
  /// Body models: parts with fewer points than this are merged without the local ICP (project choice).
  int model_part_min_points = 30;
  /// Body models: radius of the final Moving Least Squares smoothing (a plane fitted to the
  /// neighbours, the point projected on it), m; 0 = none (4.2.3; radius unstated: project choice).
  double mls_radius_m = 0.03;
  /// SVMs of 4.2.6 (RBF kernel on z-scored descriptors; the thesis gives no kernel: project choice):
  /// soft-margin C.
  double svm_c = 10.0;
  /// RBF gamma; 0 = 1 / number of features (project choice).
  double svm_gamma = 0.0;
  /// Generic SVM (4.2.6): at most this many positive and as many negative training pairs, drawn
  /// deterministically (project choice: the kernel matrix grows with the square of the pairs).
  int generic_max_pairs = 1500;

  template <class V>
  void visit(V& v) {
    v("max_link_distance_m", max_link_distance_m, "m", "segmentation: points farther from every body link are dropped", "thesis 4.2.3; value: project choice");
    v("arm_abduction_deg", arm_abduction_deg, "deg", "standard pose: arms turned out from the vertical", "thesis 4.2.3 (frontal rest pose); value: project choice");
    v("leg_abduction_deg", leg_abduction_deg, "deg", "standard pose: legs turned out from the vertical", "thesis 4.2.3; value: project choice");
    v("foot_pitch_deg", foot_pitch_deg, "deg", "standard pose: ankle-to-foot link forward and down by this angle", "project choice (simulator's average body)");
    v("orientations", orientations, "-", "link orientations Q_c of eq. 4.9: tracker | bones (from joint positions)", "thesis eq. 4.9; bones: project extension");
    v("max_orientation_error_deg", max_orientation_error_deg, "deg", "tracker orientations farther than this from the bone are computed from the joints", "project choice");
    v("test_voxel_m", test_voxel_m, "m", "voxel grid of a test cloud before matching", "thesis 4.2.3; size: project choice");
    v("model_voxel_m", model_voxel_m, "m", "voxel grid of the body models", "thesis 4.2.3; size: project choice");
    v("grid_cell_m", grid_cell_m, "m", "cell of the models' exact nearest-neighbour grid (speed only)", "project choice");
    v("icp_max_iterations", icp_max_iterations, "-", "ICP refinement: at most this many iterations", "thesis 4.2.3 [13]; PCL's default");
    v("icp_max_correspondence_m", icp_max_correspondence_m, "m", "ICP: farther pairs do not vote for the transform", "project choice");
    v("icp_epsilon_m", icp_epsilon_m, "m", "ICP stops when an iteration moves every point by less", "project choice");
    v("icp_max_points", icp_max_points, "points", "ICP: at most this many test points estimate the transform (fitness: all)", "project choice (speed)");
    v("fitness_max_distance_m", fitness_max_distance_m, "m", "fitness: a test point counts at most this distance (0 = no bound)", "thesis eq. 4.7; bound: project choice");
    v("model_part_icp_iterations", model_part_icp_iterations, "-", "body models: local ICP iterations per body part of a new frame (0 = none)", "thesis 4.2.3; count: project choice");
    v("model_part_min_points", model_part_min_points, "points", "body models: smaller parts are merged without the local ICP", "project choice");
    v("mls_radius_m", mls_radius_m, "m", "body models: Moving Least Squares (plane) smoothing radius (0 = none)", "thesis 4.2.3; radius: project choice");
    v("svm_c", svm_c, "-", "skeleton SVMs (one-vs-all, generic): soft-margin C, RBF on z-scored descriptors", "thesis 4.2.6; value: project choice");
    v("svm_gamma", svm_gamma, "-", "skeleton SVMs: RBF gamma (0 = 1 / features)", "project choice");
    v("generic_max_pairs", generic_max_pairs, "pairs", "generic SVM: positive (and as many negative) training pairs at most", "thesis 4.2.6; count: project choice");
  }
  /// Throws Error("reid_longterm", "<key>: ...") (defined in src/reid/longterm_options.cpp).
  void validate() const;
};

/// ROS 1 adapters (ros/, docs/ros.md): tf frames, topic synchronisation, markers and the bag reader's
/// topics. Only the ROS nodes and the bag reader use them; the algorithms never see ROS.
struct RosOptions {
  /// World frame of tracks and markers (REP-105: a fixed frame such as "world", "map" or "odom").
  std::string world_frame = "world";
  /// Robot frames for the bag writer's odometry (REP-105).
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  /// Tracker node: without a tf from the detection's camera frame to world_frame, use the detector's
  /// ground plane as the world (a static camera; thesis 3.3.2), as tracker.world_frame "ground" does.
  bool fallback_to_ground = true;
  /// Longest wait for a transform at a message's stamp, s.
  double tf_timeout = 0.1;
  /// Tracker node: detection arrays held for time-stamp ordering (tracker.max_delay) are released
  /// when no array has arrived for this long (wall clock, s): the end of a bag, every camera stopped.
  double idle_flush = 0.5;
  /// Detector node: input "images" (registered depth + colour + camera info, approximate-time
  /// synchronised) or "cloud" (an organized XYZRGB PointCloud2).
  std::string input = "images";
  /// Approximate-time synchroniser queue (messages per topic) and largest stamp spread of a set, s.
  int sync_queue = 10;
  double sync_max_interval = 0.05;
  /// Subscriber / publisher queue sizes (messages).
  int queue_size = 5;
  /// Detector node: also publish the colour image with the detections drawn (debug_image).
  bool debug_image = false;
  /// Tracker node: rviz markers (boxes, ids, trajectories) and how many positions a trajectory keeps.
  bool markers = true;
  int trajectory_length = 100;
  /// Bag reader (`rgbd-people track x.bag`) and writer (`simulate --format bag`): topics, KTP-era
  /// openni_launch names (thesis B.1.2 KTP bags: RGB, registered depth, odometry, tf).
  std::string bag_depth_topic = "/camera/depth_registered/image_raw";
  std::string bag_color_topic = "/camera/rgb/image_color";
  std::string bag_camera_info_topic = "/camera/rgb/camera_info";
  /// An organized sensor_msgs/PointCloud2 topic read instead of depth + colour when not empty.
  std::string bag_points_topic = "";
  std::string bag_odometry_topic = "/odom";
  std::string bag_truth_topic = "/rgbd_people/ground_truth";
  /// Largest stamp difference between a depth image and the colour image paired with it, s.
  double bag_max_pair_interval = 0.02;

  template <class V>
  void visit(V& v) {
    v("world_frame", world_frame, "-", "tf frame of tracks and markers", "REP-105 (fixed frame)");
    v("odom_frame", odom_frame, "-", "odometry frame written into bags", "REP-105");
    v("base_frame", base_frame, "-", "robot base frame written into bags", "REP-105");
    v("fallback_to_ground", fallback_to_ground, "-", "without a tf to world_frame, use the detector's ground plane", "thesis 3.3.2 (static camera)");
    v("tf_timeout", tf_timeout, "s", "longest wait for a transform at a message's stamp", "project choice");
    v("idle_flush", idle_flush, "s", "tracker node releases held detections after this long without input", "project choice (> a loaded detector's frame time)");
    v("input", input, "-", "detector node input: images (depth + colour + camera info) or cloud (PointCloud2)", "thesis 3.8 (any driver)");
    v("sync_queue", sync_queue, "msgs", "approximate-time synchroniser queue per topic", "project choice (message_filters default scale)");
    v("sync_max_interval", sync_max_interval, "s", "largest stamp spread of a synchronised set", "project choice (Kinect registration: < 1 frame)");
    v("queue_size", queue_size, "msgs", "subscriber and publisher queue sizes", "project choice");
    v("debug_image", debug_image, "-", "detector node publishes the colour image with its detections", "project choice");
    v("markers", markers, "-", "tracker node publishes rviz markers", "project choice");
    v("trajectory_length", trajectory_length, "positions", "positions kept per track trajectory marker", "project choice");
    v("bag_depth_topic", bag_depth_topic, "-", "depth image topic read from / written to bags", "KTP-era openni_launch names (thesis B.1.2)");
    v("bag_color_topic", bag_color_topic, "-", "colour image topic in bags", "KTP-era openni_launch names (thesis B.1.2)");
    v("bag_camera_info_topic", bag_camera_info_topic, "-", "camera info topic in bags", "KTP-era openni_launch names (thesis B.1.2)");
    v("bag_points_topic", bag_points_topic, "-", "organized PointCloud2 topic read instead of images when set", "project choice");
    v("bag_odometry_topic", bag_odometry_topic, "-", "nav_msgs/Odometry topic in bags", "thesis B.1.2 (KTP robot odometry)");
    v("bag_truth_topic", bag_truth_topic, "-", "ground-truth topic written by the simulator", "project choice");
    v("bag_max_pair_interval", bag_max_pair_interval, "s", "largest depth-colour stamp difference when pairing bag images", "project choice (< 1 frame at 30 Hz)");
  }

  /// Throws Error("ros", "<key>: ...") for an invalid value (defined in src/io/ros_options.cpp).
  void validate() const;
};

/// Frame selection of long-term re-identification (thesis 4.2.7: "we discarded the frames with at least
/// one not tracked joint", kept Kinect frames with a face near the head joint, and NiTE's impossible
/// poses "are automatically detected by our algorithm and discarded"; docs/reid-longterm.md, "Frame
/// selection"). The thresholds are project choices: the thesis gives none.
struct FrameSelectionOptions {
  /// Every joint must be Tracked (4.2.7).
  bool require_all_tracked = true;
  /// Kinect20 only (back views come mirrored, thesis A.1): how back views are dropped. "face": a frame
  /// is kept only with a face found near the head joint (the thesis's test; reid::FaceFinder, section
  /// reid_face), when the views were searched for faces (views without colour fall back to "pose");
  /// "pose": the skeleton must face the camera (max_view_angle_deg) with its feet pointing towards it.
  std::string kinect_view_check = "face";
  /// Kinect20, "pose" check: the skeleton's front within this angle of the direction to the camera, deg.
  double max_view_angle_deg = 70.0;
  /// Kinect20, "pose" check: the feet (ankle -> foot, mean of both) must point towards the camera by at least
  /// this much, m; a mirrored back view keeps its feet where they are, pointing away.
  double min_feet_towards_camera_m = 0.0;
  /// A knee may bend backwards (foot in front of the thigh's line) by at most this angle, deg
  /// (anatomically ~10; the trackers' foot noise, 4 cm on a 45 cm shank, adds up to ~15).
  double max_knee_hyperextension_deg = 30.0;
  /// Legs crossing: the left knee or foot at most this far to the right of the right one, m.
  double max_leg_crossing_m = 0.05;
  /// Legs interpenetrating: the two shanks (knee-foot) at least this far apart, m.
  double min_leg_gap_m = 0.02;
  /// Left and right arm (leg) lengths may differ by at most this share of the longer one.
  double max_limb_asymmetry = 0.3;
  /// Sequences: a bone may differ from its median over the sequence's accepted frames by at most
  /// this share of the median or min_length_tolerance_m, whichever is larger (the trackers' joint
  /// noise is 2-8 cm per axis: a bone between two extremity joints varies by ~6 cm at one sigma).
  double max_length_deviation = 0.25;
  double min_length_tolerance_m = 0.15;

  template <class V>
  void visit(V& v) {
    v("require_all_tracked", require_all_tracked, "-", "drop frames with a joint not Tracked", "thesis 4.2.7");
    v("kinect_view_check", kinect_view_check, "-", "Kinect20: drop back views by a face near the head joint (face) or by the skeleton's front and feet (pose)", "thesis 4.2.7 (face); pose: project choice");
    v("max_view_angle_deg", max_view_angle_deg, "deg", "Kinect20, pose check: the skeleton's front at most this far from the direction to the camera", "project choice");
    v("min_feet_towards_camera_m", min_feet_towards_camera_m, "m", "Kinect20, pose check: the feet (ankle -> foot) point towards the camera by at least this (mirrored back views fail)", "thesis A.1; value: project choice");
    v("max_knee_hyperextension_deg", max_knee_hyperextension_deg, "deg", "impossible poses: a knee bent backwards by more is rejected", "thesis 4.2.7; value: project choice");
    v("max_leg_crossing_m", max_leg_crossing_m, "m", "impossible poses: left knee/foot at most this far right of the right one", "thesis 4.2.7; value: project choice");
    v("min_leg_gap_m", min_leg_gap_m, "m", "impossible poses: the shanks at least this far apart", "thesis 4.2.7; value: project choice");
    v("max_limb_asymmetry", max_limb_asymmetry, "-", "left and right arm (leg) lengths differ by at most this share", "project choice");
    v("max_length_deviation", max_length_deviation, "-", "sequences: a bone at most this share off its median over the accepted frames", "project choice");
    v("min_length_tolerance_m", min_length_tolerance_m, "m", "sequences: ... or this far, whichever is larger", "project choice (trackers' joint noise)");
  }
  /// Throws Error("reid_frames", "<key>: ...") (defined in src/reid/longterm_select.cpp).
  void validate() const;
};

/// The face search of long-term re-identification's face baseline (thesis 4.2.7 and A.1, Fig. A.3:
/// "the search region is limited to a small neighborhood of the 2D location of the head, as provided
/// by the skeletal tracker"; Viola-Jones [119]; docs/reid-longterm.md, "Faces").
struct FaceOptions {
  /// OpenCV's frontal-face Haar cascade (Debian package opencv-data). alt2 rather than default: on the
  /// BIWI-like walking views that pass the pose test it finds 32 faces of 60 against 24, with no false
  /// face in 48 back views for either (docs/results.md, "Faces in the benchmarks").
  std::string cascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml";
  /// A nominal head width that sizes the search window from the head joint's depth, m (project
  /// choice: 0.088 of a 1.8 m stature).
  double head_width_m = 0.16;
  /// The search window: a square this many head widths wide centred on the projected head joint
  /// (project choice; the thesis gives no size).
  double search_head_widths = 3.0;
  /// The window is scaled so that a head is this many pixels wide before the cascade runs (its
  /// windows start at 24 px; heads at 3.5 m are about 25 px wide in VGA; project choice).
  double scaled_head_px = 72.0;
  /// Cascade: scale step between window sizes (OpenCV's default).
  double scale_factor = 1.1;
  /// Cascade: overlapping detections needed for a face (OpenCV's default).
  int min_neighbors = 3;
  /// Cascade: smallest face, pixels of the scaled window (project choice: 30 of a 72 px head).
  int min_face_px = 30;
  /// A face counts only when its centre is at most this many head widths from the head joint
  /// (project choice).
  double max_offset_head_widths = 0.5;

  template <class V>
  void visit(V& v) {
    v("cascade", cascade, "-", "Viola-Jones frontal-face cascade file", "thesis 4.2.7 [119]; Debian opencv-data");
    v("head_width_m", head_width_m, "m", "nominal head width sizing the search window from the head joint's depth", "project choice");
    v("search_head_widths", search_head_widths, "-", "face search window: this many head widths around the projected head joint", "thesis 4.2.7, A.1; size: project choice");
    v("scaled_head_px", scaled_head_px, "px", "the window is scaled so that a head is this wide before the cascade", "project choice (cascade windows start at 24 px)");
    v("scale_factor", scale_factor, "-", "cascade: scale step between window sizes", "OpenCV default");
    v("min_neighbors", min_neighbors, "-", "cascade: overlapping detections needed for a face", "OpenCV default");
    v("min_face_px", min_face_px, "px", "cascade: smallest face in the scaled window", "project choice");
    v("max_offset_head_widths", max_offset_head_widths, "-", "a face's centre at most this many head widths from the head joint", "project choice");
  }
  /// Throws Error("reid_face", "<key>: ...") (defined in src/reid/longterm_face.cpp).
  void validate() const;
};

/// The whole configuration: one section per component. Later components add their section here.
struct Config {
  IoOptions io;
  OutputOptions output;
  SensorOptions sensor;
  SimSkeletonOptions sim_skeleton;
  GroundOptions ground;
  DetectorOptions detector;
  ColorClassifierOptions color_classifier;
  TrackerOptions tracker;
  ReidOptions reid;
  ReidTrackOptions reid_track;
  LongTermReidOptions reid_longterm;
  FrameSelectionOptions reid_frames;
  FaceOptions reid_face;
  SkeletonOptions skeleton;
  SkeletonTrainOptions skeleton_train;
  ActionOptions action;
  RosOptions ros;

  template <class V>
  void visit(V& v) {
    v.section("io", io);
    v.section("output", output);
    v.section("sensor", sensor);
    v.section("sim_skeleton", sim_skeleton);
    v.section("ground", ground);
    v.section("detector", detector);
    v.section("color_classifier", color_classifier);
    v.section("tracker", tracker);
    v.section("reid", reid);
    v.section("reid_track", reid_track);
    v.section("reid_longterm", reid_longterm);
    v.section("reid_frames", reid_frames);
    v.section("reid_face", reid_face);
    v.section("skeleton", skeleton);
    v.section("skeleton_train", skeleton_train);
    v.section("action", action);
    v.section("ros", ros);
  }
};

/// One row of the parameter table.
struct ParameterInfo {
  std::string key;          ///< dotted key, e.g. "io.depth_scale"
  std::string type;         ///< "double", "int", "bool", "string"
  std::string default_value;///< the default, as YAML text
  std::string unit;         ///< unit or "-"
  std::string description;  ///< one line
  std::string source;       ///< thesis section / table or other origin
};

/// Every parameter of `Config` with its current value (defaults for a default-constructed Config).
std::vector<ParameterInfo> listParameters(const Config& config = Config());

/// Loads a YAML config file over `config`: keys absent from the file keep their value. Unknown keys,
/// wrong types and non-finite numbers throw Error naming the file and the key.
void loadConfigFile(const std::string& path, Config& config);
/// The same from YAML text; `source` names it in errors.
void loadConfigText(const std::string& yaml, const std::string& source, Config& config);
/// Sets one parameter from "section.key=value" text (command-line overrides).
void setParameter(Config& config, const std::string& assignment);

/// The configuration as YAML (every key, with its description as a comment).
std::string dumpConfigYaml(const Config& config);
/// The parameter table as Markdown (the body of docs/parameters.md).
std::string parametersMarkdown();

}  // namespace rgbd_people
