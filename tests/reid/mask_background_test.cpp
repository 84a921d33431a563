// reid.mask_background (src/reid/descriptors2d.cpp): with it, the 2D descriptors of joints whose
// pattern reaches over the person's silhouette do not depend on what is behind the person; without
// it they do. The pixels on the mask are described unchanged.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd_people/reid/options.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::reid {
namespace {

const Intrinsics kK = Intrinsics::kinectV1().scaled(0.5);  // 320 x 240, f = 262.5
constexpr double kZ = 2.0;                                  // r = 13.1 px at R = 0.1 m

// A 320 x 240 view: background = smooth random texture of `background_seed`, the person = a plain
// grey rectangle (x 100-219, y 30-209) with a darker band (y 110-129) and the mask on it; 20 joints
// at y 60-177: the even ones on the rectangle's left or right edge (their discs reach the
// background), the odd ones on its centre line (what SIFT, BRIEF and ORB read stays on the person).
PersonView view(int background_seed) {
  cv::RNG rng(static_cast<std::uint64_t>(background_seed));
  cv::Mat noise(240, 320, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  cv::normalize(noise, noise, 10, 245, cv::NORM_MINMAX);
  cv::Mat grey;
  noise.convertTo(grey, CV_8U);
  const cv::Rect body(100, 30, 120, 180);
  grey(body).setTo(cv::Scalar(150));
  grey(cv::Rect(100, 110, 120, 20)).setTo(cv::Scalar(90));
  PersonView v;
  cv::cvtColor(grey, v.frame.color, cv::COLOR_GRAY2BGR);
  v.frame.color_intrinsics = kK;
  v.mask = cv::Mat::zeros(240, 320, CV_8U);
  v.mask(body).setTo(cv::Scalar(255));
  Skeleton sk(JointSet::Kinect20);
  for (std::size_t i = 0; i < sk.size(); ++i) {
    const int k = int(i) / 2;
    const float y = 60.0f + 13.0f * float(k);
    const float x = i % 2 == 0 ? (k % 2 == 0 ? 102.0f : 217.0f) : 160.0f;  // edge or centre
    sk[i].position = kK.backproject(x, y, kZ);
    sk[i].state = JointState::Tracked;
  }
  v.skeleton = sk;
  v.person = 1;
  v.sequence = 1;
  return v;
}

Signature run(const std::string& method, bool mask_background, const PersonView& v) {
  ReidOptions o;
  o.method = method;
  o.mask_background = mask_background;
  o.radius_m = 0.10;  // the view's geometry: centre joints' patterns stay on the person at R = 0.1 m
  return makeExtractor(o)->compute(v);
}

double rowDistance(const Signature& a, const Signature& b, int i) {
  return cv::norm(a.rows.row(i), b.rows.row(i), a.metric == Metric::Hamming ? cv::NORM_HAMMING : cv::NORM_L2);
}

TEST(MaskBackground, OnByDefault) { EXPECT_TRUE(ReidOptions().mask_background); }

TEST(MaskBackground, EdgeJointsNoLongerDependOnTheBackground) {
  const PersonView a = view(1), b = view(2);
  for (const std::string method : {"sift", "brief", "orb"}) {
    const Signature a0 = run(method, false, a), b0 = run(method, false, b);
    const Signature a1 = run(method, true, a), b1 = run(method, true, b);
    for (int i = 0; i < 20; ++i) {
      ASSERT_TRUE(a0.valid[std::size_t(i)] && b0.valid[std::size_t(i)] && a1.valid[std::size_t(i)] &&
                  b1.valid[std::size_t(i)])
          << method << " joint " << i;
      const bool edge = i % 2 == 0;
      // Masked: the same rows whatever the background, for every joint.
      EXPECT_EQ(rowDistance(a1, b1, i), 0.0) << method << " joint " << i;
      if (edge) {
        // Unmasked, an edge joint's row changes with the background...
        EXPECT_GT(rowDistance(a0, b0, i), 0.0) << method << " joint " << i;
      } else {
        // ...a centre joint's (disc inside the person) does not, masked or not.
        EXPECT_EQ(rowDistance(a0, b0, i), 0.0) << method << " joint " << i;
        if (method != "orb") {
          EXPECT_EQ(rowDistance(a0, a1, i), 0.0) << method << " joint " << i;
        }
      }
    }
  }
}

TEST(MaskBackground, MaskOnTheDepthGridAtHalfResolution) {
  // A 160 x 120 mask (the depth grid) gives the same rows as the full-size one: the rectangle's
  // edges are on even pixels, so nearest-neighbour upsampling restores it exactly.
  PersonView a = view(1), b = view(2);
  cv::Mat small;
  cv::resize(a.mask, small, cv::Size(160, 120), 0, 0, cv::INTER_NEAREST);
  a.frame.depth = cv::Mat::zeros(120, 160, CV_16U);
  a.mask = small;
  const Signature full = run("sift", true, b), half = run("sift", true, a);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(full.valid[std::size_t(i)] && half.valid[std::size_t(i)]) << i;
    EXPECT_EQ(rowDistance(full, half, i), 0.0) << i;
  }
}

}  // namespace
}  // namespace rgbd_people::reid
