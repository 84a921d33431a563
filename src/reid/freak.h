// Private: FREAK (Alahi, Ortiz and Vandergheynst, CVPR 2012), the project's own implementation
// (OpenCV's lives in the contrib module xfeatures2d, not in Debian's build). docs/reid-descriptors.md.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <opencv2/core/types.hpp>

#include "box_sampler.h"

namespace rgbd_people::reid::detail {

/// Retinal sampling pattern, in units of the eq. 4.1 radius r: a centre field and 7 rings of 6
/// receptive fields (43), ring k (0 = innermost) at radius rho_k = (2/3) 2^((k - 6) / 2), odd rings
/// turned by 30 degrees; field k is smoothed by the mean over a square of half-side rho_k / 2
/// (the centre takes ring 0's), so fields overlap and grow with the distance to the centre, and the
/// outermost reach rho_6 + rho_6 / 2 = r. 512 tests compare pairs of fields: of the 903 pairs, the
/// 512 with the smallest distance relative to their sizes, |c_a - c_b| / (s_a + s_b) (neighbouring
/// fields at every scale; the paper learnt its pairs from data, which we do not have), in that order.
/// Bit k (byte k / 8, bit k % 8, least significant first) is 1 when I(b_k) - I(a_k) > 1e-3.
/// Orientation (optional; off in the re-identification extractor, see docs): the paper's estimate
/// from long pairs, here the 42 pairs of the two outer rings that are at least 90 degrees apart,
/// O = sum (I(a) - I(b)) (c_a - c_b) / |c_a - c_b|; the pattern is then turned by atan2(O_y, O_x).
class Freak {
 public:
  static constexpr int kFields = 43;
  static constexpr int kPairs = 512;
  static constexpr int kBytes = kPairs / 8;
  /// Outermost reach, in units of r: the outer squares' corners, (2/3 + sqrt(2)/3) r, at any turn.
  static constexpr double kReach = 2.0 / 3.0 + 1.41421356237 / 3.0;

  struct Field {
    cv::Point2d centre;  ///< units of r
    double half_side;    ///< units of r
  };
  static const std::array<Field, kFields>& fields();
  static const std::vector<std::pair<int, int>>& pairs();              ///< the 512 descriptor tests
  static const std::vector<std::pair<int, int>>& orientationPairs();   ///< the 42 long pairs

  /// Pattern orientation in radians (image axes, y down) at a keypoint.
  static double orientation(const BoxSampler& image, cv::Point2f centre, double radius);
  /// Writes kBytes bytes with the pattern turned by `angle` radians (0 = upright).
  static void describe(const BoxSampler& image, cv::Point2f centre, double radius, double angle, std::uint8_t* out);
};

}  // namespace rgbd_people::reid::detail
