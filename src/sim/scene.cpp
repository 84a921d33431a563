// Rooms: YAML loader and built-in rooms (docs/simulator-sensor.md, "Room files").
#include "rgbd_people/sim/scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "rgbd_people/core/error.h"
#include "yaml_reader.h"

namespace rgbd_people::sim {

Eigen::Vector3d Scene::floorNormal() const {
  const double axis = floor_tilt_axis_deg * M_PI / 180.0;
  const Eigen::Vector3d dir(std::cos(axis), std::sin(axis), 0.0);
  return Eigen::AngleAxisd(floor_tilt_deg * M_PI / 180.0, dir) * Eigen::Vector3d::UnitZ();
}

double Scene::floorHeight(double x, double y) const {
  const Eigen::Vector3d n = floorNormal();
  return -(n.x() * x + n.y() * y) / n.z();
}

namespace {

using detail::Reader;
using detail::readLight;

cv::Vec3b colour(const Reader& r, const YAML::Node& n, const std::string& key) {
  const Eigen::VectorXd v = r.vec(n, key, 3);
  for (int i = 0; i < 3; ++i)
    if (v[i] < 0 || v[i] > 255) r.fail(key, "components must lie in [0, 255]");
  return cv::Vec3b(static_cast<std::uint8_t>(std::lround(v[2])), static_cast<std::uint8_t>(std::lround(v[1])),
                   static_cast<std::uint8_t>(std::lround(v[0])));
}

Material material(const Reader& r, const YAML::Node& n, const std::string& key, const Material& def) {
  Material m = def;
  if (!n) return m;
  r.keys(n, key, {"rgb", "rgb2", "texture", "texture_scale", "ir_reflectivity"});
  if (n["rgb"]) m.bgr = colour(r, n["rgb"], Reader::join(key, "rgb"));
  if (n["rgb2"]) m.bgr2 = colour(r, n["rgb2"], Reader::join(key, "rgb2"));
  if (n["texture"]) {
    static const std::map<std::string, int> names{{"none", 0}, {"stripes", 1}, {"checks", 2}, {"noise", 3}};
    const std::string t = r.text(n["texture"], Reader::join(key, "texture"));
    const auto it = names.find(t);
    if (it == names.end()) r.fail(Reader::join(key, "texture"), "unknown texture '" + t + "' (none, stripes, checks, noise)");
    m.texture = it->second;
  }
  m.texture_scale = r.positive(n, key, "texture_scale", m.texture_scale);
  m.ir_reflectivity = r.number(n, key, "ir_reflectivity", m.ir_reflectivity);
  if (m.ir_reflectivity < 0 || m.ir_reflectivity > 1)
    r.fail(Reader::join(key, "ir_reflectivity"), "must lie in [0, 1], got " + Reader::fmt(m.ir_reflectivity));
  return m;
}

Eigen::Matrix3d yaw(double deg) { return Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

Primitive makeBox(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yaw_deg, const Material& m) {
  Primitive p;
  p.kind = Primitive::Kind::Box;
  p.box.centre = centre;
  p.box.half = half;
  p.box.rotation = yaw(yaw_deg);
  p.material = m;
  return p;
}

Primitive makeCapsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, const Material& m) {
  Primitive p;
  p.kind = Primitive::Kind::Capsule;
  p.capsule.a = a;
  p.capsule.b = b;
  p.capsule.radius = radius;
  p.material = m;
  return p;
}

/// A vertical slab from 2D point `from` to `to` (z from `bottom` to `top`), optionally with openings.
void addWall(Scene& s, const Reader& r, const YAML::Node& n, const std::string& key, const Material& defm,
             bool allow_openings) {
  std::set<std::string> allowed{"from", "to", "height", "thickness", "material"};
  if (allow_openings) allowed.insert("openings");
  else allowed.insert("type");
  r.keys(n, key, allowed);
  const Eigen::Vector2d a = r.vec(r.required(n, key, "from"), Reader::join(key, "from"), 2);
  const Eigen::Vector2d b = r.vec(r.required(n, key, "to"), Reader::join(key, "to"), 2);
  const double height =
      r.positive(n, key, "height", allow_openings ? (s.ceiling_height > 0 ? s.ceiling_height : 2.6) : 1.8);
  const double thick = r.positive(n, key, "thickness", allow_openings ? 0.12 : 0.05);
  const Material m = material(r, n["material"], Reader::join(key, "material"), defm);
  const double len = (b - a).norm();
  if (!(len > 1e-3)) r.fail(Reader::join(key, "to"), "wall has zero length");
  const Eigen::Vector2d dir = (b - a) / len;
  const double yaw_deg = std::atan2(dir.y(), dir.x()) * 180.0 / M_PI;
  // Openings as [start, end, height] along the wall.
  struct Gap { double s0, s1, h; };
  std::vector<Gap> gaps;
  if (allow_openings && n["openings"]) {
    const YAML::Node os = n["openings"];
    const std::string okey = Reader::join(key, "openings");
    if (!os.IsSequence()) r.fail(okey, "expected a list");
    for (std::size_t i = 0; i < os.size(); ++i) {
      const std::string k = okey + "[" + std::to_string(i) + "]";
      r.keys(os[i], k, {"at", "width", "height"});
      const double at = r.number(r.required(os[i], k, "at"), Reader::join(k, "at"));
      const double w = r.positive(os[i], k, "width", 0.9);
      const double h = r.positive(os[i], k, "height", 2.1);
      if (at - w / 2 < 0 || at + w / 2 > len) r.fail(k, "opening does not fit in the wall (length " + Reader::fmt(len) + " m)");
      gaps.push_back({at - w / 2, at + w / 2, std::min(h, height)});
    }
    std::sort(gaps.begin(), gaps.end(), [](const Gap& x, const Gap& y) { return x.s0 < y.s0; });
    for (std::size_t i = 1; i < gaps.size(); ++i)
      if (gaps[i].s0 < gaps[i - 1].s1) r.fail(okey, "openings overlap");
  }
  // The wall reaches 0.2 m below the floor so that a tilted floor leaves no gap under it.
  const double below = 0.2;
  auto piece = [&](double s0, double s1, double z0, double z1) {
    if (s1 - s0 < 1e-6 || z1 - z0 < 1e-6) return;
    const Eigen::Vector2d mid = a + dir * (0.5 * (s0 + s1));
    const double lift = s.floorHeight(mid.x(), mid.y());
    s.objects.push_back(makeBox(Eigen::Vector3d(mid.x(), mid.y(), lift + 0.5 * (z0 + z1)),
                                Eigen::Vector3d(0.5 * (s1 - s0), 0.5 * thick, 0.5 * (z1 - z0)), yaw_deg, m));
  };
  double s0 = 0;
  for (const Gap& g : gaps) {
    piece(s0, g.s0, -below, height);
    piece(g.s0, g.s1, g.h, height);  // lintel above a door
    s0 = g.s1;
  }
  piece(s0, len, -below, height);
}

void addObject(Scene& s, const Reader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsMap()) r.fail(key, "expected a mapping");
  const std::string type = r.text(r.required(n, key, "type"), Reader::join(key, "type"));
  const std::string mk = Reader::join(key, "material");
  auto lift = [&](Eigen::Vector3d p) {
    p.z() += s.floorHeight(p.x(), p.y());
    return p;
  };
  Material def;
  if (type == "box") {
    r.keys(n, key, {"type", "centre", "size", "yaw_deg", "material"});
    const Eigen::Vector3d c = r.vec(r.required(n, key, "centre"), Reader::join(key, "centre"), 3);
    const Eigen::Vector3d size = r.vec(r.required(n, key, "size"), Reader::join(key, "size"), 3);
    if (!(size.minCoeff() > 0)) r.fail(Reader::join(key, "size"), "sizes must be positive");
    s.objects.push_back(makeBox(lift(c), size / 2, r.number(n, key, "yaw_deg", 0.0), material(r, n["material"], mk, def)));
  } else if (type == "table") {
    r.keys(n, key, {"type", "at", "size", "yaw_deg", "material", "top_thickness", "leg_radius"});
    const Eigen::Vector2d at = r.vec(r.required(n, key, "at"), Reader::join(key, "at"), 2);
    const Eigen::Vector3d size = r.vec(r.required(n, key, "size"), Reader::join(key, "size"), 3);
    if (!(size.minCoeff() > 0)) r.fail(Reader::join(key, "size"), "sizes must be positive");
    const double yd = r.number(n, key, "yaw_deg", 0.0);
    const double top = r.positive(n, key, "top_thickness", 0.04);
    const double leg = r.positive(n, key, "leg_radius", 0.025);
    if (top >= size.z()) r.fail(Reader::join(key, "top_thickness"), "must be smaller than the table height");
    const Material m = material(r, n["material"], mk, def);
    const Eigen::Matrix3d R = yaw(yd);
    const Eigen::Vector3d c(at.x(), at.y(), size.z() - top / 2);
    s.objects.push_back(makeBox(lift(c), Eigen::Vector3d(size.x() / 2, size.y() / 2, top / 2), yd, m));
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d off = R * Eigen::Vector3d(((i & 1) ? 1 : -1) * (size.x() / 2 - 2 * leg),
                                                      ((i & 2) ? 1 : -1) * (size.y() / 2 - 2 * leg), 0.0);
      const Eigen::Vector3d foot = lift(Eigen::Vector3d(at.x() + off.x(), at.y() + off.y(), leg));
      s.objects.push_back(makeCapsule(foot, foot + Eigen::Vector3d(0, 0, size.z() - top - leg), leg, m));
    }
  } else if (type == "divider") {
    addWall(s, r, n, key, def, false);
  } else if (type == "capsule") {
    r.keys(n, key, {"type", "a", "b", "radius", "material"});
    const Eigen::Vector3d a = r.vec(r.required(n, key, "a"), Reader::join(key, "a"), 3);
    const Eigen::Vector3d b = r.vec(r.required(n, key, "b"), Reader::join(key, "b"), 3);
    r.required(n, key, "radius");
    s.objects.push_back(makeCapsule(lift(a), lift(b), r.positive(n, key, "radius", 0.1), material(r, n["material"], mk, def)));
  } else if (type == "sphere") {
    r.keys(n, key, {"type", "centre", "radius", "material"});
    const Eigen::Vector3d c = lift(r.vec(r.required(n, key, "centre"), Reader::join(key, "centre"), 3));
    r.required(n, key, "radius");
    s.objects.push_back(makeCapsule(c, c, r.positive(n, key, "radius", 0.1), material(r, n["material"], mk, def)));
  } else if (type == "ellipsoid") {
    r.keys(n, key, {"type", "centre", "radii", "yaw_deg", "material"});
    Primitive p;
    p.kind = Primitive::Kind::Ellipsoid;
    p.ellipsoid.centre = lift(r.vec(r.required(n, key, "centre"), Reader::join(key, "centre"), 3));
    p.ellipsoid.radii = r.vec(r.required(n, key, "radii"), Reader::join(key, "radii"), 3);
    if (!(p.ellipsoid.radii.minCoeff() > 0)) r.fail(Reader::join(key, "radii"), "radii must be positive");
    p.ellipsoid.rotation = yaw(r.number(n, key, "yaw_deg", 0.0));
    p.material = material(r, n["material"], mk, def);
    s.objects.push_back(p);
  } else if (type == "coat_stand") {
    // A pole on a round foot with a head and four hooks: person-sized, capsules only.
    r.keys(n, key, {"type", "at", "height", "material"});
    const Eigen::Vector2d at = r.vec(r.required(n, key, "at"), Reader::join(key, "at"), 2);
    const double h = r.positive(n, key, "height", 1.75);
    Material dm;
    dm.bgr = cv::Vec3b(40, 60, 90);
    const Material m = material(r, n["material"], mk, dm);
    const Eigen::Vector3d base = lift(Eigen::Vector3d(at.x(), at.y(), 0.0));
    for (int i = 0; i < 3; ++i) {  // three feet
      const double ang = i * 2 * M_PI / 3;
      const Eigen::Vector3d f = base + Eigen::Vector3d(0.25 * std::cos(ang), 0.25 * std::sin(ang), 0.03);
      s.objects.push_back(makeCapsule(base + Eigen::Vector3d(0, 0, 0.12), f, 0.02, m));
    }
    s.objects.push_back(makeCapsule(base + Eigen::Vector3d(0, 0, 0.1), base + Eigen::Vector3d(0, 0, h - 0.05), 0.025, m));
    s.objects.push_back(makeCapsule(base + Eigen::Vector3d(0, 0, h - 0.05), base + Eigen::Vector3d(0, 0, h - 0.05), 0.05, m));
    for (int i = 0; i < 4; ++i) {  // hooks
      const double ang = i * M_PI / 2 + M_PI / 4;
      const Eigen::Vector3d root = base + Eigen::Vector3d(0, 0, h - 0.2);
      s.objects.push_back(makeCapsule(root, root + Eigen::Vector3d(0.15 * std::cos(ang), 0.15 * std::sin(ang), 0.1), 0.015, m));
    }
  } else if (type == "plant") {
    // A pot, a stem and a bushy crown of ellipsoids (person-sized when height ~ 1.6 m).
    r.keys(n, key, {"type", "at", "height", "material", "pot_material"});
    const Eigen::Vector2d at = r.vec(r.required(n, key, "at"), Reader::join(key, "at"), 2);
    const double h = r.positive(n, key, "height", 1.6);
    if (h < 0.6) r.fail(Reader::join(key, "height"), "a plant must be at least 0.6 m tall");
    Material leaves;
    leaves.bgr = cv::Vec3b(40, 120, 50);
    leaves.bgr2 = cv::Vec3b(20, 80, 30);
    leaves.texture = 3;
    leaves.texture_scale = 0.03;
    Material pot;
    pot.bgr = cv::Vec3b(50, 80, 160);
    leaves = material(r, n["material"], mk, leaves);
    pot = material(r, n["pot_material"], Reader::join(key, "pot_material"), pot);
    const Eigen::Vector3d base = lift(Eigen::Vector3d(at.x(), at.y(), 0.0));
    s.objects.push_back(makeCapsule(base + Eigen::Vector3d(0, 0, 0.17), base + Eigen::Vector3d(0, 0, 0.2), 0.17, pot));
    s.objects.push_back(makeCapsule(base + Eigen::Vector3d(0, 0, 0.3), base + Eigen::Vector3d(0, 0, h - 0.4), 0.02, pot));
    const double crown[5][4] = {{0, 0, h - 0.3, 0.28}, {0.15, 0.05, h - 0.55, 0.2}, {-0.12, 0.1, h - 0.6, 0.2},
                                {0.02, -0.15, h - 0.5, 0.2}, {0, 0, h - 0.12, 0.14}};
    for (const auto& c : crown) {
      Primitive p;
      p.kind = Primitive::Kind::Ellipsoid;
      p.ellipsoid.centre = base + Eigen::Vector3d(c[0], c[1], c[2]);
      p.ellipsoid.radii = Eigen::Vector3d(c[3], c[3] * 0.9, c[3] * 0.8);
      p.material = leaves;
      s.objects.push_back(p);
    }
  } else {
    r.fail(Reader::join(key, "type"),
           "unknown object type '" + type + "' (box, table, divider, capsule, sphere, ellipsoid, coat_stand, plant)");
  }
}

// Built-in rooms: the same text as data/rooms/<name>.yaml (a test checks they agree).
const std::map<std::string, std::string>& builtins() {
  static const std::map<std::string, std::string> rooms{
      // BUILTIN-ROOMS-BEGIN
      {"corridor", R"yaml(# Built-in room "corridor": a 2.6 m wide, 20 m long corridor with side doors and a slightly tilted floor.
# The robot usually starts at the origin looking along +x. Schema: docs/simulator-sensor.md.
name: corridor
floor:
  tilt_deg: 1.5
  tilt_axis_deg: 90
  material: {rgb: [120, 125, 130], rgb2: [105, 110, 115], texture: noise, texture_scale: 0.2}
ceiling: {height: 2.6, material: {rgb: [235, 235, 230]}}   # walls default to this height
light: {direction: [0.0, 0.2, 1.0], ambient: 0.45, diffuse: 0.55}
walls:
  - {from: [-2.0, -1.3], to: [18.0, -1.3], material: {rgb: [225, 225, 215], rgb2: [205, 205, 195], texture: stripes, texture_scale: 1.2},
     openings: [{at: 5.0, width: 0.9, height: 2.1}, {at: 12.0, width: 0.9, height: 2.1}]}
  - {from: [18.0, 1.3], to: [-2.0, 1.3], material: {rgb: [225, 225, 215]},
     openings: [{at: 9.0, width: 1.2, height: 2.2}]}
  - {from: [18.0, -1.3], to: [18.0, 1.3], material: {rgb: [180, 190, 200]}}
  - {from: [-2.0, 1.3], to: [-2.0, -1.3], material: {rgb: [180, 190, 200]}}
objects:
  - {type: box, centre: [7.5, 1.05, 0.45], size: [0.4, 0.4, 0.9], material: {rgb: [60, 60, 180]}}
  - {type: box, centre: [14.0, -1.0, 0.6], size: [0.5, 0.5, 1.2], material: {rgb: [40, 40, 40], ir_reflectivity: 0.1}}
  - {type: plant, at: [3.0, 1.0], height: 1.5}
  - {type: coat_stand, at: [10.5, -1.0], height: 1.8}
)yaml"},
      {"lab", R"yaml(# Built-in room "lab": a 10 x 7 m laboratory with a door, tables, boxes, a divider, a coat stand and a plant.
# The robot usually starts at the origin looking along +x. Schema: docs/simulator-sensor.md.
name: lab
floor:
  tilt_deg: 0
  material: {rgb: [150, 140, 125], rgb2: [135, 125, 110], texture: checks, texture_scale: 0.5}
ceiling: {height: 2.8, material: {rgb: [235, 235, 230]}}   # walls default to this height
light: {direction: [0.4, -0.3, 1.0], ambient: 0.4, diffuse: 0.6}
walls:
  - {from: [-1.5, -3.5], to: [8.5, -3.5], material: {rgb: [215, 210, 200]}}
  - {from: [8.5, -3.5], to: [8.5, 3.5], material: {rgb: [200, 205, 215]},
     openings: [{at: 2.0, width: 0.9, height: 2.1}]}
  - {from: [8.5, 3.5], to: [-1.5, 3.5], material: {rgb: [215, 210, 200]},
     openings: [{at: 7.0, width: 1.0, height: 2.1}]}
  - {from: [-1.5, 3.5], to: [-1.5, -3.5], material: {rgb: [190, 195, 200]}}
objects:
  - {type: table, at: [4.0, -2.6], size: [1.6, 0.8, 0.75], material: {rgb: [160, 110, 70], texture: stripes, texture_scale: 0.03, rgb2: [140, 95, 60]}}
  - {type: table, at: [6.5, 2.7], size: [1.2, 0.7, 0.72], yaw_deg: 10, material: {rgb: [230, 230, 225]}}
  - {type: box, centre: [7.6, -2.8, 0.3], size: [0.6, 0.5, 0.6], yaw_deg: 15, material: {rgb: [180, 140, 90]}}
  - {type: box, centre: [7.6, -2.8, 0.8], size: [0.45, 0.4, 0.4], yaw_deg: 5, material: {rgb: [170, 130, 85]}}
  - {type: box, centre: [2.2, 3.0, 0.25], size: [0.5, 0.5, 0.5], material: {rgb: [25, 25, 30], ir_reflectivity: 0.05}}
  - {type: divider, from: [5.5, 0.8], to: [5.5, 2.4], height: 1.7, thickness: 0.05, material: {rgb: [70, 90, 140]}}
  - {type: coat_stand, at: [0.2, 3.0], height: 1.75}
  - {type: plant, at: [8.0, 3.0], height: 1.6}
)yaml"},
      {"office", R"yaml(# Built-in room "office": a 7 x 6 m office with desks, a room divider, shelves and a plant.
# The robot usually starts at the origin looking along +x. Schema: docs/simulator-sensor.md.
name: office
floor:
  tilt_deg: 0
  material: {rgb: [90, 100, 120], rgb2: [80, 90, 110], texture: noise, texture_scale: 0.05}
ceiling: {height: 2.7, material: {rgb: [235, 235, 230]}}   # walls default to this height
light: {direction: [-0.3, 0.3, 1.0], ambient: 0.35, diffuse: 0.65}
walls:
  - {from: [-1.0, -3.0], to: [6.0, -3.0], material: {rgb: [230, 225, 210]}}
  - {from: [6.0, -3.0], to: [6.0, 3.0], material: {rgb: [210, 220, 230]},
     openings: [{at: 4.5, width: 0.9, height: 2.1}]}
  - {from: [6.0, 3.0], to: [-1.0, 3.0], material: {rgb: [230, 225, 210]}}
  - {from: [-1.0, 3.0], to: [-1.0, -3.0], material: {rgb: [210, 220, 230]}}
objects:
  - {type: table, at: [3.0, -2.5], size: [1.4, 0.7, 0.74], material: {rgb: [200, 200, 200]}}
  - {type: table, at: [5.4, 0.0], size: [0.7, 1.4, 0.74], material: {rgb: [200, 200, 200]}}
  - {type: box, centre: [3.0, -2.6, 0.95], size: [0.5, 0.05, 0.4], material: {rgb: [20, 20, 20], ir_reflectivity: 0.05}}
  - {type: box, centre: [1.5, 2.8, 0.9], size: [1.2, 0.35, 1.8], material: {rgb: [150, 100, 60], rgb2: [110, 70, 40], texture: stripes, texture_scale: 0.45}}
  - {type: divider, from: [3.5, -0.5], to: [3.5, 1.3], height: 1.6, thickness: 0.06, material: {rgb: [110, 130, 110], rgb2: [95, 115, 95], texture: noise, texture_scale: 0.02}}
  - {type: box, centre: [0.5, -2.7, 0.2], size: [0.4, 0.3, 0.4], material: {rgb: [40, 150, 200]}}
  - {type: plant, at: [5.6, 2.6], height: 1.7}
  - {type: ellipsoid, centre: [4.6, 2.5, 0.3], radii: [0.3, 0.3, 0.3], material: {rgb: [200, 60, 60]}}
)yaml"},
      // BUILTIN-ROOMS-END
  };
  return rooms;
}

}  // namespace

namespace {
Scene buildScene(const YAML::Node& root, const std::string& source);
}  // namespace

Scene parseScene(const std::string& yaml, const std::string& source) {
  const YAML::Node root = detail::loadYaml(yaml, source);
  try {
    return buildScene(root, source);
  } catch (const YAML::Exception& e) {  // safety net: a node of an unexpected shape
    throw Error(source, "malformed room (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
}

namespace {

Scene buildScene(const YAML::Node& root, const std::string& source) {
  const Reader r(source);
  if (!root.IsMap()) r.fail("", "a room file must be a YAML mapping");
  r.keys(root, "", {"name", "floor", "ceiling", "light", "walls", "objects"});
  Scene s;
  s.name = root["name"] ? r.text(root["name"], "name") : std::string("room");
  Plane floor;
  floor.material.bgr = cv::Vec3b(110, 120, 130);
  if (const YAML::Node f = root["floor"]) {
    r.keys(f, "floor", {"tilt_deg", "tilt_axis_deg", "material"});
    s.floor_tilt_deg = r.number(f, "floor", "tilt_deg", 0.0);
    s.floor_tilt_axis_deg = r.number(f, "floor", "tilt_axis_deg", 0.0);
    if (std::abs(s.floor_tilt_deg) > 20) r.fail("floor.tilt_deg", "must lie in [-20, 20] degrees");
    floor.material = material(r, f["material"], "floor.material", floor.material);
  }
  floor.normal = s.floorNormal();
  floor.offset = 0.0;
  s.planes.push_back(floor);
  if (const YAML::Node c = root["ceiling"]) {
    r.keys(c, "ceiling", {"height", "material"});
    r.required(c, "ceiling", "height");
    s.ceiling_height = r.positive(c, "ceiling", "height", 2.7);
    Plane ceiling;
    ceiling.normal = -Eigen::Vector3d::UnitZ();
    ceiling.offset = -s.ceiling_height;
    ceiling.material.bgr = cv::Vec3b(235, 235, 235);
    ceiling.material = material(r, c["material"], "ceiling.material", ceiling.material);
    s.planes.push_back(ceiling);
  }
  if (const YAML::Node l = root["light"]) s.light = readLight(r, l, "light", s.light);
  Material wall;
  wall.bgr = cv::Vec3b(200, 205, 210);
  if (const YAML::Node ws = root["walls"]) {
    if (!ws.IsSequence()) r.fail("walls", "expected a list");
    for (std::size_t i = 0; i < ws.size(); ++i) addWall(s, r, ws[i], "walls[" + std::to_string(i) + "]", wall, true);
  }
  if (const YAML::Node os = root["objects"]) {
    if (!os.IsSequence()) r.fail("objects", "expected a list");
    for (std::size_t i = 0; i < os.size(); ++i) addObject(s, r, os[i], "objects[" + std::to_string(i) + "]");
  }
  return s;
}

}  // namespace

Scene loadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open the room file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path, "read error");
  return parseScene(ss.str(), path);
}

std::vector<std::string> builtinSceneNames() {
  std::vector<std::string> names;
  for (const auto& kv : builtins()) names.push_back(kv.first);
  return names;
}

const std::string& builtinSceneYaml(const std::string& name) {
  const auto it = builtins().find(name);
  if (it == builtins().end()) {
    std::string known;
    for (const auto& kv : builtins()) known += (known.empty() ? "" : ", ") + kv.first;
    throw Error(name, "no such built-in room (" + known + ")");
  }
  return it->second;
}

std::vector<Primitive> mannequin(int person, double x, double y, double yaw, double height, const Material& clothes) {
  const double k = height / 1.75;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d base(x, y, 0.0);
  // Body coordinates: x forward, y left, z up, metres for a 1.75 m person.
  auto P = [&](double bx, double by, double bz) -> Eigen::Vector3d { return base + R * (k * Eigen::Vector3d(bx, by, bz)); };
  Material skin;
  skin.bgr = cv::Vec3b(120, 150, 200);
  Material trousers;
  trousers.bgr = cv::Vec3b(90, 60, 40);
  std::vector<Primitive> out;
  auto add = [&](BodyPart part, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, const Material& m) {
    Primitive p = makeCapsule(a, b, r * k, m);
    p.person = person;
    p.part = part;
    out.push_back(p);
  };
  add(BodyPart::Head, P(0, 0, 1.63), P(0, 0, 1.66), 0.1, skin);
  add(BodyPart::Neck, P(0, 0, 1.47), P(0, 0, 1.53), 0.05, skin);
  add(BodyPart::Torso, P(0, 0, 1.12), P(0, 0, 1.33), 0.16, clothes);
  add(BodyPart::Pelvis, P(0, 0, 0.95), P(0, 0, 1.0), 0.15, trousers);
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;  // left = +y
    const bool left = side == 0;
    add(left ? BodyPart::UpperArmLeft : BodyPart::UpperArmRight, P(0, s * 0.21, 1.40), P(0, s * 0.23, 1.12), 0.045, clothes);
    add(left ? BodyPart::ForearmLeft : BodyPart::ForearmRight, P(0, s * 0.23, 1.12), P(0.02, s * 0.24, 0.88), 0.038, clothes);
    add(left ? BodyPart::HandLeft : BodyPart::HandRight, P(0.02, s * 0.24, 0.80), P(0.02, s * 0.24, 0.80), 0.045, skin);
    add(left ? BodyPart::ThighLeft : BodyPart::ThighRight, P(0, s * 0.09, 0.90), P(0, s * 0.09, 0.50), 0.07, trousers);
    add(left ? BodyPart::ShinLeft : BodyPart::ShinRight, P(0, s * 0.09, 0.50), P(0, s * 0.09, 0.10), 0.05, trousers);
    add(left ? BodyPart::FootLeft : BodyPart::FootRight, P(0.0, s * 0.09, 0.04), P(0.14, s * 0.09, 0.04), 0.04, trousers);
  }
  return out;
}

Scene scene(const std::string& name_or_path) {
  auto ends = [&](const std::string& suf) {
    return name_or_path.size() >= suf.size() &&
           name_or_path.compare(name_or_path.size() - suf.size(), suf.size(), suf) == 0;
  };
  if (ends(".yaml") || ends(".yml")) return loadScene(name_or_path);
  return parseScene(builtinSceneYaml(name_or_path), "built-in room " + name_or_path);
}

}  // namespace rgbd_people::sim
