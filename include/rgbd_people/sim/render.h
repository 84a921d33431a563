// Exact ray-cast rendering of primitives and planes into true depth, colour and label images.
#pragma once

#include <opencv2/core/mat.hpp>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/sim/primitives.h"
#include "rgbd_people/sim/scene.h"

namespace rgbd_people::sim {

struct RenderOptions {
  double near = 0.05;   ///< nearest depth rendered, m
  double far = 30.0;    ///< farthest depth rendered, m (NaN beyond)
};

/// Visible and unoccluded pixel counts of one person.
struct PersonPixels {
  int person = 0;
  int visible = 0;     ///< pixels where this person is the nearest surface
  int unoccluded = 0;  ///< pixels the person's own primitives cover with every other surface removed
  double visibleFraction() const { return unoccluded > 0 ? double(visible) / unoccluded : 0.0; }
};

/// What the renderer produces (images are (re)allocated to the intrinsics' size).
struct RenderOutput {
  cv::Mat depth;         ///< CV_32FC1, true depth along the optical axis (m), NaN where nothing in range
  cv::Mat color;         ///< CV_8UC3 BGR, Lambert + ambient shading of the (textured) albedo
  cv::Mat person;        ///< CV_16UC1 person id (0 = scenery / nothing)
  cv::Mat part;          ///< CV_8UC1 BodyPart label (0 = none)
  cv::Mat reflectivity;  ///< CV_32FC1 Material::ir_reflectivity of the visible surface (0 where nothing)
  std::vector<PersonPixels> people;  ///< one entry per person id present, ascending ids
};

/// Renders `primitives` and `planes` seen from a camera at T_world_camera.
///
/// Depth is exact: each pixel centre's ray is intersected analytically with the shapes (capsules,
/// ellipsoids, box faces, planes). Bounded shapes are only cast inside their projected screen
/// rectangle (capsules, ellipsoids) or the projected polygon of their front faces (boxes); planes
/// are solved per pixel. Thread-compatible; no global state.
void render(const std::vector<Primitive>& primitives, const std::vector<Plane>& planes, const Light& light,
            const Intrinsics& intrinsics, const Pose& T_world_camera, RenderOutput& out,
            const RenderOptions& options = {});

/// Renders a room together with extra primitives (people).
void render(const Scene& scene, const std::vector<Primitive>& people, const Intrinsics& intrinsics,
            const Pose& T_world_camera, RenderOutput& out, const RenderOptions& options = {});

}  // namespace rgbd_people::sim
