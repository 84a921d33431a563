// Intrinsics YAML reader and writer (docs/formats-images.md).
#include "rgbd_people/io/intrinsics_yaml.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"

namespace rgbd_people {
namespace {

constexpr int kMaxImageSide = 1 << 16;

std::string oneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

double readNumber(const YAML::Node& node, const std::string& key, const std::string& source) {
  if (!node || !node.IsScalar()) throw Error(source, "key '" + key + "' must be a number");
  double value = std::numeric_limits<double>::quiet_NaN();
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw Error(source, "key '" + key + "' is not a number: '" + oneLine(node.Scalar()) + "'");
  }
  if (!std::isfinite(value)) throw Error(source, "key '" + key + "' is not finite (" + oneLine(node.Scalar()) + ")");
  return value;
}

int readSize(const YAML::Node& node, const std::string& key, const std::string& source) {
  if (!node)
    throw Error(source, "missing key '" + key + "': intrinsics hold for the image size they were calibrated at; give "
                        "width and height (or --intrinsics fx,fy,cx,cy for the input's own size)");
  const double value = readNumber(node, key, source);
  if (value <= 0 || value != std::floor(value) || value > kMaxImageSide)
    throw Error(source, "key '" + key + "' must be a positive integer up to " + std::to_string(kMaxImageSide) +
                            " (got " + oneLine(node.Scalar()) + ")");
  return static_cast<int>(value);
}

double readRequired(const YAML::Node& map, const std::string& key, const std::string& source) {
  const YAML::Node node = map[key];
  if (!node) throw Error(source, "missing key '" + key + "'");
  return readNumber(node, key, source);
}

void checkFocal(double value, const std::string& key, const std::string& source) {
  if (!(value > 0)) throw Error(source, "key '" + key + "' must be positive (got " + std::to_string(value) + ")");
}

void checkPrincipal(double value, int size, const std::string& key, const std::string& source) {
  if (value < -0.5 || value > size - 0.5)
    throw Error(source, "key '" + key + "' = " + std::to_string(value) + " lies outside the image (0.." +
                            std::to_string(size - 1) + ")");
}

Intrinsics parseFlat(const YAML::Node& root, const std::string& source) {
  Intrinsics k;
  k.width = readSize(root["width"], "width", source);
  k.height = readSize(root["height"], "height", source);
  k.fx = readRequired(root, "fx", source);
  k.fy = readRequired(root, "fy", source);
  k.cx = readRequired(root, "cx", source);
  k.cy = readRequired(root, "cy", source);
  checkFocal(k.fx, "fx", source);
  checkFocal(k.fy, "fy", source);
  checkPrincipal(k.cx, k.width, "cx", source);
  checkPrincipal(k.cy, k.height, "cy", source);
  return k;
}

Intrinsics parseRos(const YAML::Node& root, const std::string& source) {
  Intrinsics k;
  k.width = readSize(root["image_width"], "image_width", source);
  k.height = readSize(root["image_height"], "image_height", source);
  const YAML::Node matrix = root["camera_matrix"];
  if (!matrix.IsMap()) throw Error(source, "key 'camera_matrix' must be a map with rows, cols and data");
  const YAML::Node rows = matrix["rows"], cols = matrix["cols"];
  if (rows && readNumber(rows, "camera_matrix.rows", source) != 3)
    throw Error(source, "key 'camera_matrix.rows' must be 3");
  if (cols && readNumber(cols, "camera_matrix.cols", source) != 3)
    throw Error(source, "key 'camera_matrix.cols' must be 3");
  const YAML::Node data = matrix["data"];
  if (!data || !data.IsSequence() || data.size() != 9)
    throw Error(source, "key 'camera_matrix.data' must be a list of 9 numbers");
  double m[9];
  for (std::size_t i = 0; i < 9; ++i)
    m[i] = readNumber(data[i], "camera_matrix.data[" + std::to_string(i) + "]", source);
  if (m[1] != 0 || m[3] != 0 || m[6] != 0 || m[7] != 0 || m[8] != 1)
    throw Error(source, "key 'camera_matrix.data' is not of the form [fx, 0, cx, 0, fy, cy, 0, 0, 1] "
                        "(skew or scale is not supported)");
  k.fx = m[0];
  k.cx = m[2];
  k.fy = m[4];
  k.cy = m[5];
  checkFocal(k.fx, "camera_matrix.data[0] (fx)", source);
  checkFocal(k.fy, "camera_matrix.data[4] (fy)", source);
  checkPrincipal(k.cx, k.width, "camera_matrix.data[2] (cx)", source);
  checkPrincipal(k.cy, k.height, "camera_matrix.data[5] (cy)", source);

  // Lens distortion is not modelled: refuse a calibration that has some rather than ignore it.
  const YAML::Node distortion = root["distortion_coefficients"];
  if (distortion) {
    YAML::Node values = distortion.IsMap() ? distortion["data"] : distortion;
    if (values && !values.IsSequence())
      throw Error(source, "key 'distortion_coefficients.data' must be a list of numbers");
    if (values) {
      for (std::size_t i = 0; i < values.size(); ++i) {
        const double d = readNumber(values[i], "distortion_coefficients.data[" + std::to_string(i) + "]", source);
        if (d != 0)
          throw Error(source, "non-zero lens distortion (distortion_coefficients.data[" + std::to_string(i) +
                                  "]) is not supported: give the intrinsics of rectified images");
      }
    }
  }
  return k;
}

}  // namespace

Intrinsics parseIntrinsicsYaml(const std::string& text, const std::string& source) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw Error(source, "not a YAML map of intrinsics (expected fx, fy, cx, cy, width, height)");
    const bool flat = root["fx"] || root["fy"] || root["cx"] || root["cy"] || root["width"] || root["height"];
    const bool ros = root["camera_matrix"] || root["image_width"] || root["image_height"];
    if (flat && ros)
      throw Error(source, "mixes flat keys (fx, fy, cx, cy, width, height) and ROS camera_info keys "
                          "(image_width, image_height, camera_matrix)");
    if (!flat && !ros)
      throw Error(source, "no intrinsics found (expected fx, fy, cx, cy, width, height or a ROS camera_info "
                          "camera_matrix)");
    Intrinsics k = flat ? parseFlat(root, source) : parseRos(root, source);
    k.validate(source);
    return k;
  } catch (const YAML::Exception& e) {
    throw Error(source, "invalid YAML: " + oneLine(e.what()));
  }
}

Intrinsics readIntrinsicsYaml(const std::string& path) { return parseIntrinsicsYaml(readFile(path), path); }

std::string intrinsicsYamlText(const Intrinsics& k) {
  auto number = [](double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return std::string(buffer);
  };
  std::string text = "# Pinhole camera intrinsics, pixels (rgbd_people, docs/formats-images.md)\n";
  text += "width: " + std::to_string(k.width) + "\n";
  text += "height: " + std::to_string(k.height) + "\n";
  text += "fx: " + number(k.fx) + "\n";
  text += "fy: " + number(k.fy) + "\n";
  text += "cx: " + number(k.cx) + "\n";
  text += "cy: " + number(k.cy) + "\n";
  return text;
}

void writeIntrinsicsYaml(const std::string& path, const Intrinsics& intrinsics) {
  intrinsics.validate(path);
  // Round-trip through the parser so that we never write a file we would refuse to read.
  const std::string text = intrinsicsYamlText(intrinsics);
  parseIntrinsicsYaml(text, path);
  writeFileAtomic(path, text);
}

}  // namespace rgbd_people
