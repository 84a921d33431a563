// Validation of the long-term re-identification options (reid/longterm_options.h, section reid_longterm).
#include <cmath>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/longterm_options.h"

namespace rgbd_people {
namespace {

void check(bool ok, const std::string& key, const std::string& problem) {
  if (!ok) throw Error("reid_longterm", key + ": " + problem);
}
bool positive(double x) { return std::isfinite(x) && x > 0; }

}  // namespace

void LongTermReidOptions::validate() const {
  check(positive(max_link_distance_m), "max_link_distance_m", "must be > 0");
  check(std::isfinite(arm_abduction_deg) && arm_abduction_deg >= 0 && arm_abduction_deg <= 90, "arm_abduction_deg",
        "must be in [0, 90]");
  check(std::isfinite(leg_abduction_deg) && leg_abduction_deg >= 0 && leg_abduction_deg <= 45, "leg_abduction_deg",
        "must be in [0, 45]");
  check(std::isfinite(foot_pitch_deg) && foot_pitch_deg >= -45 && foot_pitch_deg <= 60, "foot_pitch_deg",
        "must be in [-45, 60]");
  check(enumName(orientations)[0] != '?', "orientations", "must be tracker or bones");
  check(std::isfinite(max_orientation_error_deg) && max_orientation_error_deg > 0 && max_orientation_error_deg <= 180,
        "max_orientation_error_deg", "must be in (0, 180]");
  check(std::isfinite(test_voxel_m) && test_voxel_m >= 0, "test_voxel_m", "must be >= 0 (0 = no voxel grid)");
  check(std::isfinite(model_voxel_m) && model_voxel_m >= 0, "model_voxel_m", "must be >= 0 (0 = no voxel grid)");
  check(positive(grid_cell_m) && grid_cell_m >= 0.005 && grid_cell_m <= 1.0, "grid_cell_m", "must be in [0.005, 1] m");
  check(icp_max_iterations >= 0 && icp_max_iterations <= 1000, "icp_max_iterations", "must be in [0, 1000]");
  check(positive(icp_max_correspondence_m), "icp_max_correspondence_m", "must be > 0");
  check(std::isfinite(icp_epsilon_m) && icp_epsilon_m >= 0, "icp_epsilon_m", "must be >= 0");
  check(icp_max_points >= 3, "icp_max_points", "must be >= 3");
  check(std::isfinite(fitness_max_distance_m) && fitness_max_distance_m >= 0, "fitness_max_distance_m",
        "must be >= 0 (0 = no bound)");
  check(model_part_icp_iterations >= 0 && model_part_icp_iterations <= 1000, "model_part_icp_iterations",
        "must be in [0, 1000]");
  check(model_part_min_points >= 3, "model_part_min_points", "must be >= 3");
  check(std::isfinite(mls_radius_m) && mls_radius_m >= 0 && mls_radius_m <= 1, "mls_radius_m", "must be in [0, 1] m (0 = none)");
  check(positive(svm_c), "svm_c", "must be > 0");
  check(std::isfinite(svm_gamma) && svm_gamma >= 0, "svm_gamma", "must be >= 0 (0 = 1 / features)");
  check(generic_max_pairs >= 1 && generic_max_pairs <= 20000, "generic_max_pairs", "must be in [1, 20000]");
}

}  // namespace rgbd_people
