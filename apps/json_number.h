// A number in the commands' JSON output.
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace rgbd_people::cli {

/// `v` as a JSON number, or null when it is NaN or infinite (JSON has neither).
inline nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace rgbd_people::cli
