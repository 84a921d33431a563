// GravityFilter: the up direction from accelerometer samples (issue 27, gravity).
#include "rgbd_people/core/gravity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rgbd_people/core/error.h"

namespace rgbd_people {
namespace {

TEST(GravityFilter, AveragesTheWindowBeforeTheStamp) {
  GravityFilter g(0.2);
  const Eigen::Vector3d up = Eigen::Vector3d(0.1, -1.0, 0.3).normalized();
  std::mt19937 rng(5);
  std::normal_distribution<double> shake(0.0, 1.5);  // a moving robot's vibration, m/s^2
  for (int k = 0; k < 400; ++k) {                     // 200 Hz over 2 s
    const Eigen::Vector3d a = up * GravityFilter::kStandardGravity + Eigen::Vector3d(shake(rng), shake(rng), shake(rng));
    g.add(0.005 * k, a);
  }
  const auto at = g.upAt(1.0);
  ASSERT_TRUE(at);
  EXPECT_NEAR(at->norm(), 1.0, 1e-12);
  EXPECT_LT(std::acos(std::min(1.0, at->dot(up))) * 180 / M_PI, 2.0);  // 40 samples average the shaking out
  EXPECT_FALSE(g.upAt(-0.5));  // nothing before the first sample
  EXPECT_FALSE(g.upAt(3.0));   // nothing within the window before 3 s
  g.dropBefore(1.9);
  EXPECT_LT(g.size(), 400u);
  EXPECT_TRUE(g.upAt(1.99));
}

TEST(GravityFilter, RefusesWhatIsNotGravity) {
  GravityFilter g(0.1);
  g.add(0.0, Eigen::Vector3d(0, 0, 0.2));   // near free fall / not an accelerometer in m/s^2
  EXPECT_FALSE(g.upAt(0.0));
  GravityFilter h(0.1);
  h.add(0.0, Eigen::Vector3d(0, 0, NAN));   // ignored
  EXPECT_EQ(h.size(), 0u);
  h.add(0.05, Eigen::Vector3d(0, -9.8, 0));
  h.add(0.01, Eigen::Vector3d(0, -9.8, 0));  // out of order
  ASSERT_TRUE(h.upAt(0.05));
  EXPECT_NEAR(h.upAt(0.05)->y(), -1.0, 1e-12);
  EXPECT_THROW(GravityFilter(0.0), Error);
  EXPECT_THROW(GravityFilter(NAN), Error);
}

}  // namespace
}  // namespace rgbd_people
