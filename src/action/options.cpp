// Validation of the action-recognition options (action/options.h, section action).
#include <cmath>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/action/options.h"

namespace rgbd_people {
namespace {

void need(bool ok, const std::string& key, const std::string& problem) {
  if (!ok) throw Error("action", key + ": " + problem);
}
bool positive(double x) { return std::isfinite(x) && x > 0; }

}  // namespace

void ActionOptions::validate() const {
  need(positive(voxel_size), "voxel_size", "must be > 0");
  need(flow_knn >= 1, "flow_knn", "must be >= 1");
  need(std::isfinite(min_speed) && min_speed >= 0, "min_speed", "must be >= 0");
  need(std::isfinite(isolated_speed) && isolated_speed >= 0, "isolated_speed", "must be >= 0");
  need(positive(isolated_radius), "isolated_radius", "must be > 0");
  need(grid_x >= 1 && grid_y >= 1 && grid_z >= 1, "grid_x/grid_y/grid_z", "must be >= 1");
  need(positive(grid_width), "grid_width", "must be > 0");
  need(positive(grid_height), "grid_height", "must be > 0");
  need(positive(grid_depth), "grid_depth", "must be > 0");
  need(positive(grid_reference_height), "grid_reference_height", "must be > 0");
  need(frames >= 1, "frames", "must be >= 1");
  need(std::isfinite(pca_variance) && pca_variance >= 0 && pca_variance <= 1, "pca_variance", "must be in [0, 1]");
  need(enumName(classifier)[0] != '?', "classifier", "must be nn or svm");
  need(!method.empty(), "method", "must not be empty");
  need(positive(standard_height), "standard_height", "must be > 0");
  need(enumName(svm_kernel)[0] != '?', "svm_kernel", "must be linear or rbf");
  need(positive(svm_c), "svm_c", "must be > 0");
  need(body_levels >= 1 && body_levels <= 6, "body_levels", "must be in 1..6");
  need(ftp_levels >= 1 && ftp_levels <= 5, "ftp_levels", "must be in 1..5");
  need(ftp_coefficients >= 1 && ftp_coefficients <= 16, "ftp_coefficients", "must be in 1..16");
  need(std::isfinite(ftp_smooth) && ftp_smooth >= 0 && ftp_smooth <= 20, "ftp_smooth", "must be in [0, 20] frames");
  need(enumName(body_classifier)[0] != '?', "body_classifier", "must be nn or svm");
  need(std::isfinite(body_pca_variance) && body_pca_variance >= 0 && body_pca_variance <= 1, "body_pca_variance",
       "must be in [0, 1]");
  need(!online_method.empty(), "online_method", "must not be empty");
  need(positive(train_step_s), "train_step_s", "must be > 0");
  need(positive(window_s), "window_s", "must be > 0");
  need(positive(window_step_s), "window_step_s", "must be > 0");
  need(std::isfinite(min_score) && min_score >= 0 && min_score <= 1, "min_score", "must be in [0, 1]");
  need(std::isfinite(min_segment_s) && min_segment_s >= 0, "min_segment_s", "must be >= 0");
  need(smooth_windows >= 1 && smooth_windows <= 1000, "smooth_windows", "must be in 1..1000");
}

}  // namespace rgbd_people
