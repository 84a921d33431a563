// Shared by the point-cloud fuzz targets (fuzz_pcd, fuzz_ply): did a cloud survive an encode / parse
// round trip bit for bit?
#pragma once

#include <cstddef>
#include <cstring>

#include "rgbd_people/io/pcd.h"

namespace rgbd_people::fuzz {

/// Same points (bit for bit; any NaN matches any NaN, ascii does not keep NaN payloads), colours and labels.
inline bool sameCloud(const PointCloudXYZRGB& a, const PointCloudXYZRGB& b) {
  if (a.xyz.size() != b.xyz.size() || a.bgr != b.bgr || a.label != b.label) return false;
  for (std::size_t i = 0; i < a.xyz.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const float u = a.xyz[i][k], v = b.xyz[i][k];
      if (!(u != u && v != v) && std::memcmp(&u, &v, sizeof u) != 0) return false;
    }
  return true;
}

}  // namespace rgbd_people::fuzz
