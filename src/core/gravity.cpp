#include "rgbd_people/core/gravity.h"

#include <algorithm>
#include <cmath>

#include "rgbd_people/core/error.h"

namespace rgbd_people {

GravityFilter::GravityFilter(double window, std::string source) : window_(window), source_(std::move(source)) {
  if (!(window > 0) || !std::isfinite(window))
    throw Error(source_, "imu_window must be a positive number of seconds, got " + std::to_string(window));
}

void GravityFilter::add(double stamp, const Eigen::Vector3d& a) {
  if (!std::isfinite(stamp) || !a.allFinite()) return;
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), stamp,
                                   [](double s, const Sample& e) { return s < e.stamp; });
  samples_.insert(it, Sample{stamp, a});
}

std::optional<Eigen::Vector3d> GravityFilter::upAt(double stamp) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto it = std::upper_bound(samples_.begin(), samples_.end(), stamp,
                                  [](double s, const Sample& e) { return s < e.stamp; });
       it != samples_.begin();) {
    --it;
    if (it->stamp < stamp - window_) break;
    sum += it->a;
    ++n;
  }
  if (n == 0) return std::nullopt;
  const Eigen::Vector3d mean = sum / n;
  const double g = mean.norm();
  if (g < 0.5 * kStandardGravity || g > 1.5 * kStandardGravity) return std::nullopt;
  return mean / g;
}

void GravityFilter::dropBefore(double stamp) {
  while (!samples_.empty() && samples_.front().stamp < stamp - window_) samples_.pop_front();
}

}  // namespace rgbd_people
