// Private to the suites room: the clip loop of the generated skeleton views (skeleton_data.cpp).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "rgbd_people/suites/skeleton_data.h"

namespace rgbd_people::suites {

/// Number of clips a data options asks for (the suite's default when options.clips is 0).
std::size_t skeletonClipCount(const SkeletonDataOptions& options);
/// Renders the frames of clip `index` (views in frame order; deterministic from the options, the
/// config and the index alone).
void renderSkeletonClip(const SkeletonDataOptions& options, const Config& config, std::size_t index,
                        std::vector<SkeletonView>& views);
/// Renders every clip on options.jobs threads and hands each to `sink(index, views)` (called from the
/// worker threads, in any order; the views may be moved from). options.progress gets (done, total).
void forEachSkeletonClip(const SkeletonDataOptions& options, const Config& config,
                         const std::function<void(std::size_t, std::vector<SkeletonView>&)>& sink);

}  // namespace rgbd_people::suites
