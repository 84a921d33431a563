#include "freak.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>

namespace rgbd_people::reid::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRings = 7;
constexpr int kPerRing = 6;
constexpr double kTolerance = 1e-3;  // grey levels, as BRIEF's

double ringRadius(int k) { return (2.0 / 3.0) * std::pow(2.0, (k - 6) / 2.0); }
// Field index of ring k, position j (the centre is the last field, 42).
constexpr int fieldIndex(int k, int j) { return k * kPerRing + j; }
constexpr int kCentre = kRings * kPerRing;

std::array<Freak::Field, Freak::kFields> makeFields() {
  std::array<Freak::Field, Freak::kFields> f{};
  for (int k = 0; k < kRings; ++k) {
    const double rho = ringRadius(k);
    for (int j = 0; j < kPerRing; ++j) {
      const double a = (j + 0.5 * (k % 2)) * (2.0 * kPi / kPerRing);
      f[std::size_t(fieldIndex(k, j))] = {{rho * std::cos(a), rho * std::sin(a)}, rho / 2.0};
    }
  }
  f[kCentre] = {{0.0, 0.0}, ringRadius(0) / 2.0};
  return f;
}

std::vector<std::pair<int, int>> makePairs() {
  const auto& f = Freak::fields();
  // Relative distance rounded to 1e-6, so that the order does not hang on the last bits of cos/sin.
  std::vector<std::tuple<long long, int, int>> all;
  for (int a = 0; a < Freak::kFields; ++a)
    for (int b = a + 1; b < Freak::kFields; ++b) {
      const cv::Point2d d = f[std::size_t(a)].centre - f[std::size_t(b)].centre;
      const double rel = std::hypot(d.x, d.y) / (f[std::size_t(a)].half_side + f[std::size_t(b)].half_side);
      all.emplace_back(std::llround(rel * 1e6), a, b);
    }
  std::sort(all.begin(), all.end());
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < Freak::kPairs; ++i) out.emplace_back(std::get<1>(all[std::size_t(i)]), std::get<2>(all[std::size_t(i)]));
  return out;
}

std::vector<std::pair<int, int>> makeOrientationPairs() {
  // Fields of rings 5 and 6 whose angular positions differ by at least 90 degrees: 9 + 9 within
  // the rings, 24 across; a set symmetric under the pattern's 60-degree turns.
  std::vector<std::pair<int, int>> out;
  auto angleOf = [](int k, int j) { return (j + 0.5 * (k % 2)) * 60.0; };
  for (int ka = 5; ka <= 6; ++ka)
    for (int ja = 0; ja < kPerRing; ++ja)
      for (int kb = ka; kb <= 6; ++kb)
        for (int jb = (kb == ka ? ja + 1 : 0); jb < kPerRing; ++jb) {
          double d = std::fabs(angleOf(ka, ja) - angleOf(kb, jb));
          d = std::min(d, 360.0 - d);
          if (d >= 89.0) out.emplace_back(fieldIndex(ka, ja), fieldIndex(kb, jb));
        }
  return out;
}

// Mean intensity of every field with the pattern turned by (cos, sin).
void sampleFields(const BoxSampler& image, cv::Point2f c, double radius, double co, double si,
                  std::array<double, Freak::kFields>& value) {
  const auto& f = Freak::fields();
  for (int i = 0; i < Freak::kFields; ++i) {
    const cv::Point2d& p = f[std::size_t(i)].centre;
    const double x = c.x + radius * (co * p.x - si * p.y);
    const double y = c.y + radius * (si * p.x + co * p.y);
    value[std::size_t(i)] = image.mean(x, y, radius * f[std::size_t(i)].half_side);
  }
}

}  // namespace

const std::array<Freak::Field, Freak::kFields>& Freak::fields() {
  static const std::array<Field, kFields> f = makeFields();
  return f;
}
const std::vector<std::pair<int, int>>& Freak::pairs() {
  static const std::vector<std::pair<int, int>> p = makePairs();
  return p;
}
const std::vector<std::pair<int, int>>& Freak::orientationPairs() {
  static const std::vector<std::pair<int, int>> p = makeOrientationPairs();
  return p;
}

double Freak::orientation(const BoxSampler& image, cv::Point2f centre, double radius) {
  std::array<double, kFields> value{};
  sampleFields(image, centre, radius, 1.0, 0.0, value);
  const auto& f = fields();
  double ox = 0.0, oy = 0.0;
  for (const auto& [a, b] : orientationPairs()) {
    const cv::Point2d d = f[std::size_t(a)].centre - f[std::size_t(b)].centre;
    const double w = (value[std::size_t(a)] - value[std::size_t(b)]) / std::hypot(d.x, d.y);
    ox += w * d.x;
    oy += w * d.y;
  }
  return std::atan2(oy, ox);
}

void Freak::describe(const BoxSampler& image, cv::Point2f centre, double radius, double angle, std::uint8_t* out) {
  std::memset(out, 0, kBytes);
  std::array<double, kFields> value{};
  sampleFields(image, centre, radius, std::cos(angle), std::sin(angle), value);
  const auto& p = pairs();
  for (int k = 0; k < kPairs; ++k) {
    const auto& [a, b] = p[std::size_t(k)];
    if (value[std::size_t(b)] - value[std::size_t(a)] > kTolerance) out[k / 8] |= std::uint8_t(1u << (k % 8));
  }
}

}  // namespace rgbd_people::reid::detail
