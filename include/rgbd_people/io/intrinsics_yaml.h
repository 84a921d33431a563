// Pinhole intrinsics in a small YAML file (docs/formats-images.md, "Intrinsics YAML").
#pragma once

#include <string>

#include "rgbd_people/core/intrinsics.h"

namespace rgbd_people {

/// Parses intrinsics from YAML text. Two styles are accepted:
/// - flat: `fx`, `fy`, `cx`, `cy`, `width`, `height` (the style written by writeIntrinsicsYaml);
/// - ROS camera_info calibration: `image_width`, `image_height`,
///   `camera_matrix: {rows: 3, cols: 3, data: [fx, 0, cx, 0, fy, cy, 0, 0, 1]}`.
/// Throws Error(source, ...) naming the key for a missing, non-numeric, zero, negative or non-finite
/// value, a principal point outside the image, a skewed camera matrix, non-zero lens distortion or a
/// file that mixes both styles. `source` names the text in messages.
Intrinsics parseIntrinsicsYaml(const std::string& text, const std::string& source);

/// Reads and parses an intrinsics YAML file; errors name `path`.
Intrinsics readIntrinsicsYaml(const std::string& path);

/// The flat-style YAML text of `intrinsics` (17 significant digits: parsing it gives the same values).
std::string intrinsicsYamlText(const Intrinsics& intrinsics);

/// Writes `intrinsics` in the flat style, atomically. Throws Error(path, ...) for invalid intrinsics
/// or when the file cannot be written.
void writeIntrinsicsYaml(const std::string& path, const Intrinsics& intrinsics);

}  // namespace rgbd_people
