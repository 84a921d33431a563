// Private: the extractor factories behind reid::makeExtractor (src/reid/methods.cpp). Each returns
// nullptr for a method it does not implement.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rgbd_people/reid/options.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::reid::detail {

/// sift opponent-sift orb brisk akaze (OpenCV) brief freak (the project's own): src/reid/descriptors2d.cpp.
std::unique_ptr<Extractor> make2dExtractor(const ReidOptions& options);
/// surf (the project's own): src/reid/surf.cpp.
std::unique_ptr<Extractor> makeSurfExtractor(const ReidOptions& options);
/// global-hist local-hist sift-keypoints (thesis 4.1.9 baselines): src/reid/baselines.cpp.
std::unique_ptr<Extractor> makeBaselineExtractor(const ReidOptions& options);
#if RGBDP_HAVE_PCL_REID
/// pfh pfhrgb fpfh shot shotrgb (PCL): src/reid3d/descriptors3d.cpp.
std::unique_ptr<Extractor> make3dExtractor(const ReidOptions& options);
#endif

}  // namespace rgbd_people::reid::detail
