// Rooms of the synthetic world: floor, walls with doors, furniture and clutter (docs/simulator-sensor.md).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "rgbd_people/sim/primitives.h"

namespace rgbd_people::sim {

/// An unbounded plane n . p = offset (world frame, |n| = 1), e.g. the floor. The side the normal
/// points to is the visible ("front") side; the renderer also shades the back side.
struct Plane {
  Eigen::Vector3d normal{0, 0, 1};
  double offset = 0.0;
  Material material;
};

/// A directional light plus ambient term for Lambert shading.
struct Light {
  Eigen::Vector3d direction{0.3, -0.2, 1.0};  ///< towards the light (world), normalised on use
  double ambient = 0.35;                      ///< fraction of albedo seen with no direct light
  double diffuse = 0.65;                      ///< weight of the Lambert term max(0, n . l)
};

/// A room: unbounded planes (the floor) and bounded primitives (walls as thin boxes, furniture).
///
/// World frame: z is vertical (against gravity). The floor passes through the world origin; with
/// `floor_tilt_deg` = 0 it is z = 0. A tilted floor is rotated by `floor_tilt_deg` about the
/// horizontal axis at angle `floor_tilt_axis_deg` from world x; objects are placed on it: their
/// YAML z values are heights above the floor at their (x, y) (see floorHeight()).
struct Scene {
  std::string name;
  std::vector<Plane> planes;
  std::vector<Primitive> objects;
  Light light;
  double floor_tilt_deg = 0.0;
  double floor_tilt_axis_deg = 0.0;
  double ceiling_height = 0.0;  ///< height of the horizontal ceiling plane (in planes), 0 = no ceiling

  /// The floor plane's upward unit normal.
  Eigen::Vector3d floorNormal() const;
  /// World z of the floor at (x, y) (0 everywhere for an untilted floor).
  double floorHeight(double x, double y) const;
};

/// Parses a room from YAML text; `source` names it in errors ("<source>: <key>: <problem>").
Scene parseScene(const std::string& yaml, const std::string& source);
/// Loads a room file; throws Error(path, ...) when it is missing or invalid.
Scene loadScene(const std::string& path);
/// Names of the built-in rooms ("corridor", "lab", "office").
std::vector<std::string> builtinSceneNames();
/// The YAML text of a built-in room (identical to data/rooms/<name>.yaml); throws Error for unknown names.
const std::string& builtinSceneYaml(const std::string& name);
/// A built-in room by name, or a room file when `name_or_path` ends in ".yaml"/".yml".
Scene scene(const std::string& name_or_path);

/// A simple mannequin of 16 capsules/spheres (person id `person`, body-part labels set) standing on
/// z = 0 at (x, y) and facing `yaw` (radians from world x), for tests and benchmarks of the renderer and
/// the sensor. Not the articulated body model (sim/body.h); arms hang, legs straight.
std::vector<Primitive> mannequin(int person, double x, double y, double yaw, double height = 1.75,
                                 const Material& clothes = Material());

}  // namespace rgbd_people::sim
