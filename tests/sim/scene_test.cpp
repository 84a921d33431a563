// Rooms: built-in rooms, YAML schema, doors, tilted floors, one-line errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/scene.h"
#include "rgbd_people/sim/sensor.h"
#include "support/test_support.h"

namespace rgbd_people::sim {
namespace {

bool insideBox(const Primitive& p, const Eigen::Vector3d& x) {
  if (p.kind != Primitive::Kind::Box) return false;
  const Eigen::Vector3d q = p.box.rotation.transpose() * (x - p.box.centre);
  return (q.cwiseAbs() - p.box.half).maxCoeff() <= 0;
}

bool insideAnything(const Scene& s, const Eigen::Vector3d& x) {
  for (const Primitive& p : s.objects) {
    if (insideBox(p, x)) return true;
    if (p.kind == Primitive::Kind::Capsule) {
      const Eigen::Vector3d ba = p.capsule.b - p.capsule.a;
      const double t = ba.squaredNorm() > 0 ? std::clamp((x - p.capsule.a).dot(ba) / ba.squaredNorm(), 0.0, 1.0) : 0.0;
      if ((x - p.capsule.a - t * ba).norm() <= p.capsule.radius) return true;
    }
  }
  return false;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Scene, BuiltinRoomsMatchTheirFilesAndLoad) {
  const auto names = builtinSceneNames();
  ASSERT_EQ(names, (std::vector<std::string>{"corridor", "lab", "office"}));
  for (const std::string& n : names) {
    const std::string path = test::sourcePath("data/rooms/" + n + ".yaml");
    EXPECT_EQ(builtinSceneYaml(n), readFile(path)) << "data/rooms/" << n << ".yaml differs from the built-in copy";
    const Scene s = scene(n);
    const Scene f = scene(path);
    EXPECT_EQ(s.name, n);
    EXPECT_EQ(s.objects.size(), f.objects.size());
    EXPECT_EQ(s.planes.size(), 2u);  // floor and ceiling
    EXPECT_GT(s.ceiling_height, 2.0);
    EXPECT_GT(s.objects.size(), 15u) << n;  // walls + furniture + clutter
    for (const Primitive& p : s.objects) EXPECT_EQ(p.person, 0);
  }
  EXPECT_THROW(builtinSceneYaml("kitchen"), Error);
}

TEST(Scene, DoorsAreOpeningsInTheWall) {
  const Scene lab = scene("lab");
  // Lab wall 2 runs from (8.5, -3.5) to (8.5, 3.5) with a 0.9 m x 2.1 m door centred 2 m along it.
  EXPECT_FALSE(insideAnything(lab, {8.5, -1.5, 1.0}));   // in the doorway
  EXPECT_FALSE(insideAnything(lab, {8.5, -1.1, 2.0}));
  EXPECT_TRUE(insideAnything(lab, {8.5, -1.5, 2.3}));    // the lintel above it
  EXPECT_TRUE(insideAnything(lab, {8.5, -0.9, 1.0}));    // wall beside the door
  EXPECT_TRUE(insideAnything(lab, {8.5, 2.0, 1.0}));
  // Seen through the door: the depth there is beyond the wall.
  RenderOutput out;
  Pose T = cameraPoseOnRobot(planarPose(4.0, -1.5, 0.0), SensorOptions());
  render(lab, {}, Intrinsics::kinectV1(), T, out);
  EXPECT_FALSE(std::isfinite(out.depth.at<float>(240, 320)) && out.depth.at<float>(240, 320) < 4.6);
  T = cameraPoseOnRobot(planarPose(4.0, 0.5, 0.0), SensorOptions());
  render(lab, {}, Intrinsics::kinectV1(), T, out);
  EXPECT_NEAR(out.depth.at<float>(240, 320), 4.5 - 0.06, 1e-4);  // the wall's inner face
}

TEST(Scene, TiltedFloorAndObjectsStandingOnIt) {
  const Scene c = scene("corridor");
  EXPECT_DOUBLE_EQ(c.floor_tilt_deg, 1.5);
  const Eigen::Vector3d n = c.floorNormal();
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::acos(n.z()) * 180 / M_PI, 1.5, 1e-9);
  EXPECT_TRUE(c.planes[0].normal.isApprox(n));
  // floorHeight lies on the plane n . p = 0.
  for (double x : {-2.0, 5.0, 15.0})
    for (double y : {-1.0, 1.0}) EXPECT_NEAR(n.dot(Eigen::Vector3d(x, y, c.floorHeight(x, y))), 0.0, 1e-12);
  EXPECT_GT(std::abs(c.floorHeight(15.0, 0.0)), 0.3);  // a few degrees: tens of cm over 15 m
  // The corridor's clutter boxes stand on the tilted floor: their bottoms are at the floor height.
  int on_floor = 0;
  for (const Primitive& p : c.objects) {
    if (p.kind != Primitive::Kind::Box || p.box.half.z() > 0.7 || p.box.half.z() < 0.4) continue;
    const double bottom = p.box.centre.z() - p.box.half.z();
    EXPECT_NEAR(bottom, c.floorHeight(p.box.centre.x(), p.box.centre.y()), 1e-9);
    ++on_floor;
  }
  EXPECT_GE(on_floor, 2);
  const Scene flat = scene("lab");
  EXPECT_DOUBLE_EQ(flat.floorHeight(3.0, 7.0), 0.0);
}

TEST(Scene, SchemaBuildsEachObjectType) {
  const Scene s = parseScene(R"(
name: test
floor: {material: {rgb: [10, 20, 30], texture: checks, texture_scale: 0.5, rgb2: [1, 2, 3]}}
light: {direction: [0, 0, 1], ambient: 0.2, diffuse: 0.8}
walls:
  - {from: [0, 0], to: [4, 0], height: 2.5, thickness: 0.1, openings: [{at: 2, width: 1, height: 2}]}
objects:
  - {type: box, centre: [1, 1, 0.5], size: [1, 2, 1], yaw_deg: 90, material: {rgb: [255, 0, 0], ir_reflectivity: 0.1}}
  - {type: table, at: [2, 2], size: [1.2, 0.6, 0.75]}
  - {type: divider, from: [0, 3], to: [2, 3]}
  - {type: capsule, a: [0, 0, 0.5], b: [0, 0, 1.0], radius: 0.2}
  - {type: sphere, centre: [1, 0, 1], radius: 0.3}
  - {type: ellipsoid, centre: [1, 0, 1], radii: [0.1, 0.2, 0.3]}
  - {type: coat_stand, at: [3, 3]}
  - {type: plant, at: [3, 2], height: 1.5}
)", "test.yaml");
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.planes[0].material.bgr, cv::Vec3b(30, 20, 10));  // rgb in the file, BGR in memory
  EXPECT_EQ(s.planes[0].material.texture, 2);
  EXPECT_DOUBLE_EQ(s.light.ambient, 0.2);
  // Wall with a door: left piece, lintel, right piece.
  ASSERT_GE(s.objects.size(), 3u);
  EXPECT_NEAR(s.objects[0].box.half.x(), 0.75, 1e-12);
  EXPECT_NEAR(s.objects[1].box.centre.z(), 2.25, 1e-12);
  EXPECT_NEAR(s.objects[1].box.half.z(), 0.25, 1e-12);
  EXPECT_NEAR(s.objects[2].box.centre.x(), 3.25, 1e-12);
  const Primitive& box = s.objects[3];
  EXPECT_EQ(box.kind, Primitive::Kind::Box);
  EXPECT_EQ(box.material.bgr, cv::Vec3b(0, 0, 255));
  EXPECT_DOUBLE_EQ(box.material.ir_reflectivity, 0.1);
  EXPECT_TRUE((box.box.rotation * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_EQ(s.objects[4].kind, Primitive::Kind::Box);  // table top
  EXPECT_NEAR(s.objects[4].box.centre.z() + s.objects[4].box.half.z(), 0.75, 1e-12);
  int capsules = 0, ellipsoids = 0;
  for (const Primitive& p : s.objects) {
    capsules += p.kind == Primitive::Kind::Capsule;
    ellipsoids += p.kind == Primitive::Kind::Ellipsoid;
  }
  EXPECT_GE(capsules, 4 + 2 + 9 + 2);
  EXPECT_GE(ellipsoids, 1 + 5);
  // The coat stand is person-sized.
  double top = 0;
  for (const Primitive& p : s.objects)
    if (p.kind == Primitive::Kind::Capsule && std::abs(p.capsule.a.x() - 3) < 0.3 && std::abs(p.capsule.a.y() - 3) < 0.3)
      top = std::max(top, std::max(p.capsule.a.z(), p.capsule.b.z()) + p.capsule.radius);
  EXPECT_NEAR(top, 1.75, 0.01);
}

std::string errorOf(const std::string& yaml) {
  try {
    parseScene(yaml, "room.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scene, ErrorsNameTheFileAndTheKey) {
  try {
    loadScene("/nonexistent/room.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/room.yaml: cannot open the room file");
  }
  EXPECT_EQ(errorOf("objects:\n  - {type: box, centre: [0, 0, 0], size: [1, 1, 1], colour: [1, 2, 3]}\n"),
            "room.yaml: objects[0].colour: unknown key");
  EXPECT_EQ(errorOf("objects:\n  - {type: box, centre: [0, 0, 0], size: [1, -1, 1]}\n"),
            "room.yaml: objects[0].size: sizes must be positive");
  EXPECT_EQ(errorOf("objects:\n  - {type: sphere, centre: [0, .nan, 1], radius: 1}\n"),
            "room.yaml: objects[0].centre[1]: must be finite, got '.nan'");
  EXPECT_EQ(errorOf("objects:\n  - {type: sphere, centre: [0, 0, 1], radius: -0.5}\n"),
            "room.yaml: objects[0].radius: must be positive, got -0.5");
  EXPECT_EQ(errorOf("objects:\n  - {type: sphere, centre: [0, 0, 1]}\n"), "room.yaml: objects[0].radius: missing");
  EXPECT_EQ(errorOf("objects:\n  - {type: robot}\n"),
            "room.yaml: objects[0].type: unknown object type 'robot' (box, table, divider, capsule, sphere, "
            "ellipsoid, coat_stand, plant)");
  EXPECT_EQ(errorOf("walls:\n  - {from: [0, 0], to: [2, 0], openings: [{at: 1.8, width: 0.9}]}\n"),
            "room.yaml: walls[0].openings[0]: opening does not fit in the wall (length 2 m)");
  EXPECT_EQ(errorOf("walls:\n  - {from: [0, 0], to: [0, 0]}\n"), "room.yaml: walls[0].to: wall has zero length");
  EXPECT_EQ(errorOf("floor: {material: {rgb: [0, 300, 0]}}\n"), "room.yaml: floor.material.rgb: components must lie in [0, 255]");
  EXPECT_EQ(errorOf("floor: {material: {texture: plaid}}\n"),
            "room.yaml: floor.material.texture: unknown texture 'plaid' (none, stripes, checks, noise)");
  EXPECT_EQ(errorOf("floor: {tilt_deg: 45}\n"), "room.yaml: floor.tilt_deg: must lie in [-20, 20] degrees");
  EXPECT_EQ(errorOf("objects:\n  - {type: box, centre: [0, 0], size: [1, 1, 1]}\n"),
            "room.yaml: objects[0].centre: expected a list of 3 numbers");
  EXPECT_EQ(errorOf("objects:\n  - {type: box, centre: [0, 0, x], size: [1, 1, 1]}\n"),
            "room.yaml: objects[0].centre[2]: expected a number, got 'x'");
  EXPECT_EQ(errorOf("- 1\n- 2\n"), "room.yaml: a room file must be a YAML mapping");
  EXPECT_EQ(errorOf("walls:\n  - {from: [0, 0], to: [1, 0], material: {rgb: , [1, 2]: 3}}\n"),
            "room.yaml: walls[0].material: keys must be plain names");  // found by fuzzing
  EXPECT_EQ(errorOf("roof: 3\n"), "room.yaml: roof: unknown key");
  EXPECT_EQ(errorOf("ceiling: 3\n"), "room.yaml: ceiling: expected a mapping");
  EXPECT_EQ(errorOf("ceiling: {material: {rgb: [1, 2, 3]}}\n"), "room.yaml: ceiling.height: missing");
  const std::string bad = errorOf("objects: [\n");
  EXPECT_EQ(bad.rfind("room.yaml: not valid YAML (line ", 0), 0u) << bad;
  EXPECT_EQ(bad.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace rgbd_people::sim
