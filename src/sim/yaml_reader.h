// Internal: the YAML reading helpers shared by the room and scenario parsers (one-line errors
// "<source>: <key.path>: <problem>").
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/scene.h"

namespace rgbd_people::sim::detail {

/// Reads one YAML document with the source and key path for one-line errors.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw Error(source_, key.empty() ? problem : key + ": " + problem);
  }

  void keys(const YAML::Node& n, const std::string& key, const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(key, "expected a mapping");
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) fail(key, "keys must be plain names");
      const std::string k = kv.first.Scalar();
      if (!allowed.count(k)) fail(join(key, k), "unknown key");
    }
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "expected a number");
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(key, "must be finite, got '" + n.Scalar() + "'");
    return v;
  }
  double number(const YAML::Node& map, const std::string& key, const std::string& name, double def) const {
    const YAML::Node n = map[name];
    return n ? number(n, join(key, name)) : def;
  }
  double positive(const YAML::Node& map, const std::string& key, const std::string& name, double def) const {
    const double v = number(map, key, name, def);
    if (!(v > 0)) fail(join(key, name), "must be positive, got " + fmt(v));
    return v;
  }
  const YAML::Node required(const YAML::Node& map, const std::string& key, const std::string& name) const {
    const YAML::Node n = map[name];
    if (!n) fail(join(key, name), "missing");
    return n;
  }
  Eigen::VectorXd vec(const YAML::Node& n, const std::string& key, int size) const {
    if (!n.IsSequence() || int(n.size()) != size)
      fail(key, "expected a list of " + std::to_string(size) + " numbers");
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = number(n[i], key + "[" + std::to_string(i) + "]");
    return v;
  }
  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "expected a string");
    return n.Scalar();
  }
  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  std::string source_;
};

/// A `light: {direction, ambient, diffuse}` mapping over `def`.
inline Light readLight(const Reader& r, const YAML::Node& l, const std::string& key, Light def) {
  r.keys(l, key, {"direction", "ambient", "diffuse"});
  if (l["direction"]) {
    def.direction = r.vec(l["direction"], Reader::join(key, "direction"), 3);
    if (def.direction.norm() < 1e-9) r.fail(Reader::join(key, "direction"), "must not be zero");
  }
  def.ambient = r.number(l, key, "ambient", def.ambient);
  def.diffuse = r.number(l, key, "diffuse", def.diffuse);
  if (def.ambient < 0 || def.diffuse < 0) r.fail(key, "ambient and diffuse must not be negative");
  return def;
}

/// Parses YAML text; a syntax error becomes Error(source, "not valid YAML (line N): ...").
inline YAML::Node loadYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(source, "not valid YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
}

}  // namespace rgbd_people::sim::detail
