// Joint proposals from per-pixel body-part probabilities (Shotton et al. 2011, sec. 4): weighted
// mean shift on the body surface per class, modes pushed back into the body (issue 10).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "rgbd_people/pose/options.h"
#include "rgbd_people/pose/forest.h"
#include "rgbd_people/pose/person_crop.h"

namespace rgbd_people::pose {

struct JointProposal {
  Eigen::Vector3d position{0, 0, 0};  ///< camera optical frame, pushed back by the class's z_c
  double weight = 0.0;                ///< summed density weight of the mode
};

/// For each of the kBodyClasses classes, its modes sorted by decreasing weight (at most
/// options.max_proposals). Pixel weights are p(c | x) d(x)^2 (Shotton: the pixel's world area) for
/// p >= options.prob_threshold. `push_back` (one per class, m) moves each mode away from the camera.
std::vector<std::vector<JointProposal>> jointProposals(const PixelProbabilities& probs, const PersonCrop& crop,
                                                       const std::vector<float>& push_back,
                                                       const SkeletonOptions& options);

}  // namespace rgbd_people::pose
