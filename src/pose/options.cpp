// Validation of the skeletal tracker's options (pose/options.h, sections skeleton and skeleton_train).
#include <cmath>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/options.h"

namespace rgbd_people {
namespace {

void require(bool ok, const char* section, const std::string& key, const std::string& problem) {
  if (!ok) throw Error(section, key + ": " + problem);
}
bool positive(double x) { return std::isfinite(x) && x > 0; }

}  // namespace

void SkeletonOptions::validate() const {
  const char* s = "skeleton";
  require(positive(focal_px), s, "focal_px", "must be > 0");
  require(stride >= 1 && stride <= 16, s, "stride", "must be in [1, 16]");
  require(trees >= 0, s, "trees", "must be >= 0 (0 = all)");
  require(positive(background_depth), s, "background_depth", "must be > 0");
  require(positive(meanshift_bandwidth), s, "meanshift_bandwidth", "must be > 0");
  require(std::isfinite(prob_threshold) && prob_threshold >= 0 && prob_threshold < 1, s, "prob_threshold",
          "must be in [0, 1)");
  require(max_proposals >= 1, s, "max_proposals", "must be >= 1");
  require(std::isfinite(tracked_min_weight) && tracked_min_weight >= 0, s, "tracked_min_weight", "must be >= 0");
  require(positive(bone_tolerance), s, "bone_tolerance", "must be > 0");
  require(positive(min_bone_ratio) && min_bone_ratio <= 1, s, "min_bone_ratio", "must be in (0, 1]");
  require(std::isfinite(max_bone_ratio) && max_bone_ratio >= 1, s, "max_bone_ratio", "must be >= 1");
  require(std::isfinite(smoothing_gate_m) && smoothing_gate_m >= 0, s, "smoothing_gate_m", "must be >= 0");
  require(positive(smoothing_process_noise), s, "smoothing_process_noise", "must be > 0");
  require(positive(smoothing_measurement_noise), s, "smoothing_measurement_noise", "must be > 0");
  require(facing_hysteresis >= 0, s, "facing_hysteresis", "must be >= 0");
  require(positive(heading_scale_m), s, "heading_scale_m", "must be > 0");
  require(std::isfinite(heading_decay) && heading_decay >= 0 && heading_decay < 1, s, "heading_decay", "must be in [0, 1)");
  require(std::isfinite(heading_velocity_weight) && heading_velocity_weight >= 0, s, "heading_velocity_weight",
          "must be >= 0");
  require(positive(forget_after), s, "forget_after", "must be > 0");
  require(positive(mask_radius_m), s, "mask_radius_m", "must be > 0");
  require(std::isfinite(mask_floor_band_m) && mask_floor_band_m >= 0, s, "mask_floor_band_m", "must be >= 0");
}

void SkeletonTrainOptions::validate() const {
  const char* s = "skeleton_train";
  require(images >= 1, s, "images", "must be >= 1");
  require(pixels_per_image >= 1, s, "pixels_per_image", "must be >= 1");
  require(trees >= 1 && trees <= 16, s, "trees", "must be in [1, 16]");
  require(max_depth >= 1 && max_depth <= 30, s, "max_depth", "must be in [1, 30]");
  require(candidate_features >= 1, s, "candidate_features", "must be >= 1");
  require(candidate_thresholds >= 1 && candidate_thresholds <= 255, s, "candidate_thresholds", "must be in [1, 255]");
  require(positive(max_offset), s, "max_offset", "must be > 0");
  require(min_samples_leaf >= 1, s, "min_samples_leaf", "must be >= 1");
  require(std::isfinite(min_gain) && min_gain >= 0, s, "min_gain", "must be >= 0");
  require(positive(budget_minutes), s, "budget_minutes", "must be > 0");
  require(threads >= 1 && threads <= 64, s, "threads", "must be in [1, 64]");
  require(first_body_id >= 1, s, "first_body_id", "must be >= 1");
}

}  // namespace rgbd_people
