#include "brief.h"

#include <cmath>
#include <cstring>
#include <random>

namespace rgbd_people::reid::detail {
namespace {

constexpr double kSigma = 0.4;           // S / 5 in units of r (S = 2 r)
constexpr double kMaxOffset = 0.875;     // test points stay within this radius (units of r)
constexpr double kSmoothHalfSide = 0.125;  // r / 8: square of side S / 8
constexpr double kTolerance = 1e-3;      // grey levels: absorbs the rounding of the interpolated means
constexpr std::uint32_t kSeed = 20100905u;  // fixed: the pattern is part of the descriptor's definition

// Gaussian pairs by the Box-Muller transform on std::mt19937 output (whose sequence the standard
// fixes), not std::normal_distribution (whose algorithm it does not).
class GaussianSource {
 public:
  explicit GaussianSource(std::uint32_t seed) : engine_(seed) {}
  cv::Point2d next(double sigma) {
    const double u1 = (double(engine_()) + 0.5) / 4294967296.0;
    const double u2 = (double(engine_()) + 0.5) / 4294967296.0;
    const double rho = sigma * std::sqrt(-2.0 * std::log(u1));
    const double phi = 2.0 * 3.14159265358979323846 * u2;
    return {rho * std::cos(phi), rho * std::sin(phi)};
  }

 private:
  std::mt19937 engine_;
};

std::vector<Brief::Test> makePattern() {
  GaussianSource g(kSeed);
  auto point = [&g] {
    for (;;) {
      const cv::Point2d p = g.next(kSigma);
      if (std::hypot(p.x, p.y) <= kMaxOffset) return p;
    }
  };
  std::vector<Brief::Test> tests;
  tests.reserve(Brief::kTests);
  while (int(tests.size()) < Brief::kTests) {
    Brief::Test t{point(), point()};
    if (std::hypot(t.p.x - t.q.x, t.p.y - t.q.y) < 0.05) continue;  // degenerate: same pixel at any r
    tests.push_back(t);
  }
  return tests;
}

}  // namespace

const std::vector<Brief::Test>& Brief::pattern() {
  static const std::vector<Test> tests = makePattern();
  return tests;
}

void Brief::describe(const BoxSampler& image, cv::Point2f centre, double radius, std::uint8_t* out) {
  std::memset(out, 0, kBytes);
  const double h = kSmoothHalfSide * radius;
  const std::vector<Test>& tests = pattern();
  for (int k = 0; k < kTests; ++k) {
    const Test& t = tests[std::size_t(k)];
    const double ip = image.mean(centre.x + radius * t.p.x, centre.y + radius * t.p.y, h);
    const double iq = image.mean(centre.x + radius * t.q.x, centre.y + radius * t.q.y, h);
    if (iq - ip > kTolerance) out[k / 8] |= std::uint8_t(1u << (k % 8));
  }
}

}  // namespace rgbd_people::reid::detail
