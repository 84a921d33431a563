#include "rgbd_people/core/intrinsics.h"

#include <cmath>
#include <sstream>

#include "rgbd_people/core/error.h"

namespace rgbd_people {

Intrinsics Intrinsics::kinectV1() {
  return Intrinsics{kKinectFx, kKinectFy, kKinectCx, kKinectCy, kKinectWidth, kKinectHeight};
}

bool Intrinsics::valid() const {
  return std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy) && fx > 0 && fy > 0 &&
         width > 0 && height > 0;
}

void Intrinsics::validate(const std::string& source) const {
  auto bad = [&](const char* name, double value, const char* why) {
    std::ostringstream s;
    s << "invalid intrinsics: " << name << " = " << value << " (" << why << ")";
    throw Error(source, s.str());
  };
  if (!std::isfinite(fx) || fx <= 0) bad("fx", fx, "must be a positive number");
  if (!std::isfinite(fy) || fy <= 0) bad("fy", fy, "must be a positive number");
  if (!std::isfinite(cx)) bad("cx", cx, "must be finite");
  if (!std::isfinite(cy)) bad("cy", cy, "must be finite");
  if (width <= 0) bad("width", width, "must be positive");
  if (height <= 0) bad("height", height, "must be positive");
}

Intrinsics Intrinsics::scaled(double factor) const {
  Intrinsics k = *this;
  k.fx = fx * factor;
  k.fy = fy * factor;
  k.cx = (cx + 0.5) * factor - 0.5;
  k.cy = (cy + 0.5) * factor - 0.5;
  k.width = static_cast<int>(std::lround(width * factor));
  k.height = static_cast<int>(std::lround(height * factor));
  return k;
}

Intrinsics Intrinsics::resized(int new_width, int new_height) const {
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  Intrinsics k = *this;
  k.fx = fx * sx;
  k.fy = fy * sy;
  k.cx = (cx + 0.5) * sx - 0.5;
  k.cy = (cy + 0.5) * sy - 0.5;
  k.width = new_width;
  k.height = new_height;
  return k;
}

}  // namespace rgbd_people
