// Private representation of the body-part forest (include/rgbd_people/pose/forest.h), shared by
// src/pose/forest.cpp (file format, classification) and src/pose/forest_train.cpp (training).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rgbd_people/pose/forest.h"

#if defined(__SSE__) || defined(_M_X64)
#include <xmmintrin.h>
#endif

namespace rgbd_people::pose {

/// Offsets are stored as int16 in units of 1 / kOffsetScale px x m (|offset| <= kMaxOffset).
constexpr float kOffsetScale = 32.0f;
constexpr float kMaxOffset = 32767.0f / kOffsetScale;  // 1023.97 px x m

/// One node, 16 bytes. child >= 0: split, pixels with f < threshold go to child, the others to
/// child + 1 (both after this node: the tree is acyclic). child < 0: leaf number -(child + 1).
struct PackedNode {
  std::int16_t ux = 0, uy = 0, vx = 0, vy = 0;
  float threshold = 0;
  std::int32_t child = -1;
};
static_assert(sizeof(PackedNode) == 16, "PackedNode must be 16 bytes");

struct BodyPartForest::Impl {
  std::vector<std::vector<PackedNode>> trees;
  /// Leaf distributions quantized to 0..255 (the file's form), leaves x kBodyClasses.
  std::vector<std::uint8_t> leaf_q;
  /// The same as floats q / 255 (classification averages these and renormalizes each pixel).
  std::vector<float> leaf_p;
  std::vector<float> push_back;
  std::string metadata;

  void buildLeafFloats() {
    leaf_p.resize(leaf_q.size());
    for (std::size_t i = 0; i < leaf_q.size(); ++i) leaf_p[i] = leaf_q[i] * (1.0f / 255.0f);
  }
  std::size_t leaves() const { return leaf_q.size() / kBodyClasses; }
};

inline DepthFeature unpack(const PackedNode& n) {
  constexpr float s = 1.0f / kOffsetScale;
  return {n.ux * s, n.uy * s, n.vx * s, n.vy * s};
}

/// Nearest pixel of x + offset / depth, rounding half to even (the CPU's default rounding: one
/// instruction on x86-64). Values beyond the int range (tiny or non-finite depths) give INT_MIN,
/// which is outside every crop, so the probe reads the background.
inline int roundToPixel(float v) {
#if defined(__SSE__) || defined(_M_X64)
  return _mm_cvtss_si32(_mm_set_ss(v));
#else
  if (!(v > -2147483520.0f && v < 2147483520.0f)) return std::numeric_limits<int>::min();
  return static_cast<int>(std::nearbyint(v));
#endif
}
inline int probeCoord(int x, float offset, float inv_depth) {
  return roundToPixel(static_cast<float>(x) + offset * inv_depth);
}

/// Depth at a probe; outside the crop: background. The crop holds the background depth off the
/// person already (PersonCrop), so in-crop probes read the image as is.
inline float probeDepth(const float* data, std::size_t step_floats, int cols, int rows, int px, int py,
                        float background) {
  if (static_cast<unsigned>(px) >= static_cast<unsigned>(cols) || static_cast<unsigned>(py) >= static_cast<unsigned>(rows))
    return background;
  return data[static_cast<std::size_t>(py) * step_floats + static_cast<std::size_t>(px)];
}

/// Shotton eq. 1 on raw image data; depth_x is the depth at (x, y).
inline float featureResponse(float ux, float uy, float vx, float vy, const float* data, std::size_t step_floats,
                             int cols, int rows, int x, int y, float depth_x, float background) {
  const float inv = 1.0f / depth_x;
  const float a = probeDepth(data, step_floats, cols, rows, probeCoord(x, ux, inv), probeCoord(y, uy, inv), background);
  const float b = probeDepth(data, step_floats, cols, rows, probeCoord(x, vx, inv), probeCoord(y, vy, inv), background);
  return a - b;
}

/// Byte form of a forest (forest.cpp): used by serialize() and by training's metadata.
std::string serializeImpl(const BodyPartForest::Impl& impl);
/// The file's CRC32 (IEEE, zlib's), exposed for the fuzz target (which repairs it to reach the checks behind it).
std::uint32_t forestCrc32(const char* data, std::size_t n);

}  // namespace rgbd_people::pose
