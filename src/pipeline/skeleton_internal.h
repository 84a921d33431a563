// Private to the pipeline room: the clip loop of the generated skeleton views (skeleton_data.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <functional>
#include <vector>

#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/pipeline/skeleton_data.h"

namespace rgbd_people::pose {

/// Number of clips a data options asks for (the suite's default when options.clips is 0).
std::size_t skeletonClipCount(const SkeletonDataOptions& options);
/// Sensors prepared from the seed (their noise tables), made on first use; each clip captures with a
/// copy of one of them. Thread-safe.
constexpr std::size_t kSensorPool = 8;
class SensorPool {
 public:
  SensorPool(const SkeletonDataOptions& options, const Config& config);
  const sim::KinectSensor& get(std::size_t k);  ///< k < kSensorPool

 private:
  SensorOptions options_;
  IoOptions io_;
  std::uint64_t seed_ = 1;
  std::array<std::once_flag, kSensorPool> once_;
  std::array<std::optional<sim::KinectSensor>, kSensorPool> sensors_;
};
/// Renders the frames of clip `index` (views in frame order; deterministic from the options, the
/// config and the index alone). `pool`: SensorPool(options, config), made when null.
void renderSkeletonClip(const SkeletonDataOptions& options, const Config& config, std::size_t index,
                        std::vector<SkeletonView>& views, SensorPool* pool = nullptr);
/// Renders every clip on options.jobs threads and hands each to `sink(index, views)` (called from the
/// worker threads, in any order; the views may be moved from). options.progress gets (done, total).
void forEachSkeletonClip(const SkeletonDataOptions& options, const Config& config,
                         const std::function<void(std::size_t, std::vector<SkeletonView>&)>& sink);

}  // namespace rgbd_people::pose
