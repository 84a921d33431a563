// Pinhole camera intrinsics (thesis 2.1).
#pragma once

#include <Eigen/Core>
#include <string>

namespace rgbd_people {

/// Pinhole intrinsics of an image, in pixels.
///
/// Pixel convention: integer pixel (u, v) has its centre at (u, v); u grows to the right, v down.
/// A point (x, y, z) in the camera optical frame (x right, y down, z forward, metres) projects to
/// u = fx * x / z + cx, v = fy * y / z + cy. No lens distortion is modelled (Kinect-style registered
/// images are already rectified).
struct Intrinsics {
  double fx = 0.0;  ///< focal length along u, pixels
  double fy = 0.0;  ///< focal length along v, pixels
  double cx = 0.0;  ///< principal point u, pixels
  double cy = 0.0;  ///< principal point v, pixels
  int width = 0;    ///< image width, pixels
  int height = 0;   ///< image height, pixels

  /// Kinect v1 factory intrinsics at VGA (640x480): fx = fy = 525, cx = 319.5, cy = 239.5 (thesis
  /// 2.4.1; PCL's people test uses the same values). They are the defaults of the io.kinect_*
  /// parameters (io/options.h); kinectIntrinsics(const IoOptions&) gives the configured ones.
  static constexpr double kKinectFx = 525.0, kKinectFy = 525.0, kKinectCx = 319.5, kKinectCy = 239.5;
  static constexpr int kKinectWidth = 640, kKinectHeight = 480;
  static Intrinsics kinectV1();

  /// True when fx, fy > 0, width, height > 0 and every value is finite.
  bool valid() const;
  /// Throws Error(source, "...") naming the first invalid value.
  void validate(const std::string& source) const;

  /// Intrinsics of the same camera with the image resized by `factor` (0.5 = QVGA from VGA,
  /// 0.25 = QQVGA). Pixel centres are kept consistent: c' = (c + 0.5) * factor - 0.5.
  Intrinsics scaled(double factor) const;
  /// Intrinsics for the image resized to exactly width x height (anisotropic scaling allowed).
  Intrinsics resized(int new_width, int new_height) const;

  /// Back-projects pixel (u, v) at depth z (metres) into the camera optical frame.
  Eigen::Vector3d backproject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  /// Projects a camera-frame point (z > 0) into pixel coordinates.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
  /// True when (u, v) lies inside the image, [−0.5, width−0.5) x [−0.5, height−0.5).
  bool contains(double u, double v) const {
    return u >= -0.5 && v >= -0.5 && u < width - 0.5 && v < height - 0.5;
  }

  bool operator==(const Intrinsics& o) const {
    return fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy && width == o.width && height == o.height;
  }
  bool operator!=(const Intrinsics& o) const { return !(*this == o); }
};

}  // namespace rgbd_people
