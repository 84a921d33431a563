// Ground plane estimation and tracking (thesis 3.3.1): RANSAC + least squares on the voxelized cloud
// at initialisation, then a refit from the previous estimate each frame; fixed / three-point /
// locked overrides (GroundOptions, section `ground` of the parameter table).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rgbd_people/core/ground_plane.h"
#include "rgbd_people/detect/options.h"

namespace rgbd_people::detect {

/// What happened to the ground plane in one frame.
enum class GroundStatus {
  Given,        ///< mode fixed / points: the configured plane
  Initialised,  ///< found from scratch (RANSAC + least squares) in this frame
  Tracked,      ///< refitted from the previous frame's plane
  Kept,         ///< mode locked, or tracking failed this frame and the previous plane is reused
  Mount,        ///< the plane of the camera's mount (mode mount, or auto with no floor visible)
  NotFound      ///< no plane satisfies the constraints: the frame has no ground (never a guess)
};
const char* toString(GroundStatus s);

struct GroundResult {
  GroundStatus status = GroundStatus::NotFound;
  std::optional<GroundPlane> plane;  ///< empty exactly when status == NotFound
  int inliers = 0;                   ///< floor points supporting the plane in this frame
  double rms = 0.0;                  ///< RMS point-plane distance of the inliers, m
  std::string reason;                ///< why NotFound / why tracking fell back (one line), else empty
};

/// Least-squares plane through points (total least squares: the smallest eigenvector of the
/// covariance); the normal is oriented towards `up`. Throws Error when fewer than 3 points or they
/// are degenerate (collinear).
GroundPlane fitPlane(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                     const Eigen::Vector3d& up);

/// The floor plane of the camera's mount (GroundOptions::camera_height, camera_pitch_deg,
/// camera_roll_deg) in the camera optical frame. Throws Error("ground", ...) when no mount is given.
GroundPlane mountPlane(const GroundOptions& options);

/// A run's account of its ground: frames per status, and one warning line, on the first frame
/// without ground, that names the fix. The CLI commands that detect and the ROS detector node share it.
class GroundReport {
 public:
  /// Counts the frame's status; returns the warning on the first frame with status NotFound
  /// ("frame N: no ground plane (<reason>); nothing is detected without one: give ..."), else "".
  std::string add(const GroundResult& ground, std::int64_t frame);
  std::size_t frames() const;
  std::size_t framesWithoutGround() const;
  /// "initialised 1, tracked 46, not_found 2" (statuses by name).
  std::string summary() const;

 private:
  std::map<std::string, std::size_t> counts_;  ///< frames per status name
};

/// Estimates and tracks the ground plane over a sequence of frames. Deterministic (seeded RANSAC).
class GroundEstimator {
 public:
  /// Throws Error("ground: ...") for invalid options (GroundOptions::validate).
  explicit GroundEstimator(const GroundOptions& options = {});

  /// One frame: `points` is the voxelized cloud in the camera optical frame (finite points only).
  /// `up`, when given, is the frame's measured up direction (gravity, Frame::up): it replaces the
  /// expected up (up_x, up_y, up_z) and, with a mount, the mount's pitch and roll in this frame.
  /// Throws Error("ground", ...) for an `up` that is not a finite non-zero vector.
  GroundResult update(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d* up = nullptr);
  /// Forgets the tracked plane (the next update initialises again).
  void reset();
  /// The current plane (empty before the first successful update or after reset).
  const std::optional<GroundPlane>& plane() const { return plane_; }
  const GroundOptions& options() const { return options_; }

  /// Tracking: consecutive frames the previous plane is kept (status Kept) after the refit failed;
  /// the next failing frame re-initialises from scratch (docs/detection-ground.md).
  static constexpr int kMaxKeptFrames = 5;

 private:
  GroundOptions options_;
  std::optional<GroundPlane> plane_;
  std::optional<GroundPlane> given_;
  std::optional<GroundPlane> mount_;  ///< GroundOptions::hasMount(): the mount's plane
  std::uint64_t rng_state_ = 0x2545F4914F6CDD1Dull;
  int kept_frames_ = 0;  ///< consecutive tracking failures so far
};

}  // namespace rgbd_people::detect
