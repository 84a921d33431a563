// Private: BRIEF (Calonder et al., ECCV 2010), the project's own implementation (OpenCV's lives in
// the contrib module xfeatures2d, which Debian does not build). docs/reid-descriptors.md.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core/types.hpp>

#include "box_sampler.h"

namespace rgbd_people::reid::detail {

/// 256 intensity tests on a patch of side S = 2 r centred on the keypoint (r: the eq. 4.1 radius).
/// Test points are drawn once, at start-up, from an isotropic Gaussian of sigma = S / 5 = 0.4 r
/// (the paper's G II sampling, sigma^2 = S^2 / 25), redrawn when they fall outside 0.875 r, so that
/// with the smoothing square of half-side r / 8 every test stays inside the disc of radius r.
/// Smoothing: the mean over that square (the paper smooths with a 9x9 Gaussian of sigma 2 at
/// S = 48; a square of side S / 8 = 6 has the same spread within 15 %), so the whole pattern
/// scales with r. Bit k of the descriptor (byte k / 8, bit k % 8, least significant first) is 1
/// when I(q_k) - I(p_k) > 1e-3 grey levels (strict test; a uniform patch gives all zeros). Upright:
/// BRIEF has no orientation.
class Brief {
 public:
  static constexpr int kTests = 256;
  static constexpr int kBytes = kTests / 8;
  /// Outermost reach of the pattern (test point + smoothing square corner), in units of r.
  static constexpr double kReach = 0.875 + 0.125 * 1.41421356237;

  struct Test {
    cv::Point2d p, q;  ///< offsets in units of r (x right, y down)
  };
  /// The pattern: generated once from a fixed seed (std::mt19937 and the project's own Box-Muller,
  /// so it is the same on every platform).
  static const std::vector<Test>& pattern();

  /// Writes kBytes bytes. `radius` in pixels (> 0); the caller keeps the disc of radius r inside the image.
  static void describe(const BoxSampler& image, cv::Point2f centre, double radius, std::uint8_t* out);
};

}  // namespace rgbd_people::reid::detail
