// opponent-sift (src/reid/descriptors2d.cpp): SIFT on the intensity (R+G+B)/3 (the first 128
// columns) and on the two opponent-colour channels (the other 256).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd_people/reid/matching.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::reid {
namespace {

const Intrinsics kK = Intrinsics::kinectV1().scaled(0.5);  // 320 x 240

// A striped person (two colours alternating every 12 rows) on a grey background, 20 joints on it.
PersonView stripedPerson(const cv::Vec3b& a, const cv::Vec3b& b) {
  PersonView v;
  v.frame.color = cv::Mat(240, 320, CV_8UC3, cv::Scalar(128, 128, 128));
  v.frame.color_intrinsics = kK;
  const cv::Rect body(110, 20, 100, 200);
  for (int y = body.y; y < body.br().y; ++y)
    v.frame.color(cv::Rect(body.x, y, body.width, 1)).setTo((y / 12) % 2 ? cv::Scalar(a) : cv::Scalar(b));
  v.mask = cv::Mat::zeros(240, 320, CV_8U);
  v.mask(body).setTo(cv::Scalar(255));
  Skeleton sk(JointSet::Kinect20);
  for (std::size_t i = 0; i < sk.size(); ++i) {
    sk[i].position = kK.backproject(130.0 + 3.0 * double(i), 40.0 + 8.0 * double(i), 2.0);
    sk[i].state = JointState::Tracked;
  }
  v.skeleton = sk;
  return v;
}

Signature compute(const std::string& method, const PersonView& v) {
  ReidOptions o;
  o.method = method;
  return makeExtractor(o)->compute(v);
}

TEST(OpponentSift, ColourSeparatesWhatGreySiftCannot) {
  // Two people striped alike, in other hues: the opponent channels carry most of the difference.
  const PersonView red_green = stripedPerson(cv::Vec3b(40, 40, 200), cv::Vec3b(40, 200, 40));
  const PersonView blue_grey = stripedPerson(cv::Vec3b(200, 40, 40), cv::Vec3b(93, 93, 93));
  const Signature o1 = compute("opponent-sift", red_green), o2 = compute("opponent-sift", blue_grey);
  ASSERT_EQ(o1.rows.cols, 384);
  ASSERT_EQ(o1.rows.type(), CV_32F);
  EXPECT_EQ(o1.metric, Metric::L2);
  ReidOptions opt;
  opt.method = "opponent-sift";
  const double d_colour = signatureDistance(o1, o2, opt);
  const double d_self = signatureDistance(o1, compute("opponent-sift", red_green), opt);
  EXPECT_EQ(d_self, 0.0);
  EXPECT_GT(d_colour, 0.0);
  // The opponent channels carry the difference: their columns differ more than the intensity ones.
  double intensity = 0, opponent = 0;
  for (int j = 0; j < o1.rows.rows; ++j) {
    if (!o1.valid[std::size_t(j)] || !o2.valid[std::size_t(j)]) continue;
    intensity += cv::norm(o1.rows.row(j).colRange(0, 128), o2.rows.row(j).colRange(0, 128));
    opponent += cv::norm(o1.rows.row(j).colRange(128, 384), o2.rows.row(j).colRange(128, 384));
  }
  EXPECT_GT(opponent, intensity);
}

TEST(OpponentSift, RowsValidWhereSiftsAre) {
  const PersonView v = stripedPerson(cv::Vec3b(40, 40, 200), cv::Vec3b(40, 200, 40));
  const Signature o = compute("opponent-sift", v), s = compute("sift", v);
  EXPECT_EQ(o.valid, s.valid);
  int n = 0;
  for (auto x : o.valid) n += x;
  EXPECT_GT(n, 10);
}

}  // namespace
}  // namespace rgbd_people::reid
