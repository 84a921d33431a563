// ROS message <-> Frame conversions (rgbd_people_ros/frame_conversions.h): round trips, encodings,
// one-line errors naming the topic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

#include "rgbd_people/core/error.h"
#include "rgbd_people_ros/frame_conversions.h"
#include "support/test_support.h"

namespace rgbd_people {
namespace {

using namespace ros_adapter;
using test::errorOf;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// A seeded depth image (a tilted wall with a box in front, some missing pixels) and its colours.
Frame syntheticFrame(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-0.005f, 0.005f);
  std::uniform_int_distribution<int> byte(0, 255);
  Frame f;
  f.index = 3;
  f.stamp = 12.345678901;
  f.frame_id = "kinect_optical";
  f.depth_intrinsics = Intrinsics::kinectV1().resized(w, h);
  f.color_intrinsics = f.depth_intrinsics;
  f.depth.create(h, w, CV_32FC1);
  f.color.create(h, w, CV_8UC3);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      float z = 3.0f + 0.004f * static_cast<float>(u) + noise(rng);
      if (u > w / 3 && u < w / 2 && v > h / 4) z = 1.7f + noise(rng);
      if ((u * 7 + v * 13) % 23 == 0) z = kNaN;
      f.depth.at<float>(v, u) = z;
      f.color.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uchar>(byte(rng)), static_cast<uchar>(byte(rng)),
                                              static_cast<uchar>(byte(rng)));
    }
  return f;
}

bool sameFloats(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int v = 0; v < a.rows; ++v)
    if (std::memcmp(a.ptr(v), b.ptr(v), a.cols * a.elemSize()) != 0) {
      // NaN payloads may differ: compare value by value then
      for (int u = 0; u < a.cols * a.channels(); ++u) {
        const float x = a.ptr<float>(v)[u], y = b.ptr<float>(v)[u];
        if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
      }
    }
  return true;
}

sensor_msgs::Image image(const std::string& encoding, int w, int h, int bpp, int pad = 0) {
  sensor_msgs::Image m;
  m.encoding = encoding;
  m.width = static_cast<std::uint32_t>(w);
  m.height = static_cast<std::uint32_t>(h);
  m.step = static_cast<std::uint32_t>(w * bpp + pad);
  m.data.assign(static_cast<std::size_t>(m.step) * h, 0);
  return m;
}

TEST(RosConversions, DepthAndColourRoundTripBitExact) {
  const Frame f = syntheticFrame(64, 48, 1);
  const std_msgs::Header header = headerOf(f);
  EXPECT_EQ(header.frame_id, "kinect_optical");
  EXPECT_EQ(header.seq, 3u);
  const sensor_msgs::Image dmsg = depthToImage(f.depth, header);
  const sensor_msgs::Image cmsg = colorToImage(f.color, header);
  const sensor_msgs::CameraInfo info = cameraInfoFromIntrinsics(f.depth_intrinsics, header);
  EXPECT_EQ(dmsg.encoding, "32FC1");
  EXPECT_EQ(cmsg.encoding, "bgr8");
  EXPECT_EQ(dmsg.step, 64u * 4u);

  const Frame back = frameFromImages(dmsg, info, &cmsg, &info);
  EXPECT_TRUE(sameFloats(back.depth, f.depth));
  EXPECT_TRUE(rgbd_people::test::sameBytes(back.color, f.color));
  EXPECT_EQ(back.depth_intrinsics, f.depth_intrinsics);
  EXPECT_EQ(back.color_intrinsics, f.color_intrinsics);
  EXPECT_NEAR(back.stamp, f.stamp, 1e-9);
  EXPECT_EQ(back.frame_id, "kinect_optical");
  EXPECT_EQ(back.source, "depth");
  EXPECT_FALSE(back.sensor_pose.has_value());
}

TEST(RosConversions, Depth16UC1MillimetresWithZeroMissingAndByteOrder) {
  for (int big = 0; big < 2; ++big) {
    sensor_msgs::Image m = image("16UC1", 3, 2, 2, 2);  // 2 bytes padding per row
    m.is_bigendian = static_cast<std::uint8_t>(big);
    const std::uint16_t mm[6] = {1000, 0, 65535, 1, 2500, 0};
    for (int i = 0; i < 6; ++i) {
      std::uint8_t* p = m.data.data() + (i / 3) * m.step + (i % 3) * 2;
      p[big ? 1 : 0] = static_cast<std::uint8_t>(mm[i] & 0xff);
      p[big ? 0 : 1] = static_cast<std::uint8_t>(mm[i] >> 8);
    }
    const cv::Mat d = depthFromImage(m, "/d");
    ASSERT_EQ(d.type(), CV_32FC1);
    EXPECT_FLOAT_EQ(d.at<float>(0, 0), 1.0f);
    EXPECT_TRUE(std::isnan(d.at<float>(0, 1)));
    EXPECT_FLOAT_EQ(d.at<float>(0, 2), 65.535f);
    EXPECT_FLOAT_EQ(d.at<float>(1, 0), 0.001f);
    EXPECT_FLOAT_EQ(d.at<float>(1, 1), 2.5f);
    EXPECT_TRUE(std::isnan(d.at<float>(1, 2)));
  }
}

TEST(RosConversions, Depth32FC1ZeroNegativeAndInfinityAreMissing) {
  sensor_msgs::Image m = image("32FC1", 4, 1, 4);
  const float z[4] = {0.f, -1.f, std::numeric_limits<float>::infinity(), 2.25f};
  std::memcpy(m.data.data(), z, 16);
  const cv::Mat d = depthFromImage(m, "/d");
  for (int u = 0; u < 3; ++u) EXPECT_TRUE(std::isnan(d.at<float>(0, u))) << u;
  EXPECT_EQ(d.at<float>(0, 3), 2.25f);
}

TEST(RosConversions, ColourEncodingsBecomeBgr) {
  struct Case {
    const char* enc;
    int bpp;
    std::vector<std::uint8_t> pixel;
    cv::Vec3b bgr;
  };
  const Case cases[] = {{"bgr8", 3, {10, 20, 30}, {10, 20, 30}},
                        {"rgb8", 3, {10, 20, 30}, {30, 20, 10}},
                        {"bgra8", 4, {10, 20, 30, 99}, {10, 20, 30}},
                        {"rgba8", 4, {10, 20, 30, 99}, {30, 20, 10}},
                        {"mono8", 1, {77}, {77, 77, 77}}};
  for (const Case& c : cases) {
    sensor_msgs::Image m = image(c.enc, 2, 2, c.bpp, 3);
    for (int v = 0; v < 2; ++v)
      for (int u = 0; u < 2; ++u) std::memcpy(m.data.data() + v * m.step + u * c.bpp, c.pixel.data(), c.bpp);
    const cv::Mat bgr = colorFromImage(m, "/c");
    ASSERT_EQ(bgr.type(), CV_8UC3) << c.enc;
    for (int v = 0; v < 2; ++v)
      for (int u = 0; u < 2; ++u) EXPECT_EQ(bgr.at<cv::Vec3b>(v, u), c.bgr) << c.enc;
  }
}

TEST(RosConversions, BadImagesGiveOneLineErrorsNamingTheTopic) {
  sensor_msgs::Image m = image("16UC1", 4, 4, 2);
  EXPECT_EQ(errorOf([&] { depthFromImage(image("8UC3", 4, 4, 3), "/cam/depth"); }),
            "/cam/depth: unsupported depth encoding '8UC3' (expected 16UC1 millimetres or 32FC1 metres)");
  EXPECT_EQ(errorOf([&] { colorFromImage(image("yuv422", 4, 4, 2), "/cam/rgb"); }),
            "/cam/rgb: unsupported colour encoding 'yuv422' (expected bgr8, rgb8, bgra8, rgba8 or mono8)");
  sensor_msgs::Image truncated = m;
  truncated.data.resize(31);
  EXPECT_EQ(errorOf([&] { depthFromImage(truncated, "/cam/depth"); }),
            "/cam/depth: image data holds 31 bytes, step x height needs 32 (truncated message)");
  sensor_msgs::Image short_step = m;
  short_step.step = 6;
  EXPECT_NE(errorOf([&] { depthFromImage(short_step, "/cam/depth"); }).find("/cam/depth: image step 6 is shorter"),
            std::string::npos);
  EXPECT_EQ(errorOf([&] { depthFromImage(image("32FC1", 0, 4, 4), "/d"); }), "/d: image is 0x4 (empty)");

  // A depth / colour size mismatch of another aspect ratio.
  const Frame f = syntheticFrame(8, 6, 2);
  const auto header = headerOf(f);
  const sensor_msgs::Image d = depthToImage(f.depth, header);
  const sensor_msgs::CameraInfo info = cameraInfoFromIntrinsics(f.depth_intrinsics, header);
  cv::Mat wide(6, 10, CV_8UC3, cv::Scalar(1, 2, 3));
  const sensor_msgs::Image c = colorToImage(wide, header);
  ImageTopics topics{"/a/depth", "/a/info", "/a/rgb", "/a/rgb_info"};
  EXPECT_EQ(errorOf([&] { frameFromImages(d, info, &c, nullptr, topics); }),
            "/a/rgb: camera info is for 8x6 but the image is 10x6: the aspect ratios differ");
  EXPECT_EQ(errorOf([&] { frameFromImages(d, info, &c, &info, topics); }),
            "/a/rgb_info: camera info is for 8x6 but the image is 10x6: the aspect ratios differ");
  const std::string err = errorOf([&] { frameFromImages(d, info, &c, nullptr, topics); });
  EXPECT_EQ(err.find('\n'), std::string::npos);
}

TEST(RosConversions, CameraInfoIntrinsicsAndErrors) {
  const Intrinsics k{570.3, 571.1, 314.5, 235.25, 640, 480};
  const sensor_msgs::CameraInfo info = cameraInfoFromIntrinsics(k, std_msgs::Header());
  EXPECT_EQ(info.K[0], 570.3);
  EXPECT_EQ(info.P[6], 235.25);
  EXPECT_EQ(info.D.size(), 5u);
  EXPECT_EQ(intrinsicsFromCameraInfo(info, "/i"), k);
  // A 640x480 camera info used for a 320x240 registered depth image is rescaled.
  EXPECT_EQ(intrinsicsFromCameraInfo(info, "/i", 320, 240), k.resized(320, 240));
  // Size 0 in the message: the image's size.
  sensor_msgs::CameraInfo nosize = info;
  nosize.width = nosize.height = 0;
  EXPECT_EQ(intrinsicsFromCameraInfo(nosize, "/i", 640, 480), k);

  sensor_msgs::CameraInfo zero = info;
  zero.K = {};
  EXPECT_EQ(errorOf([&] { intrinsicsFromCameraInfo(zero, "/camera/rgb/camera_info"); }),
            "/camera/rgb/camera_info: camera info has zero or negative focal lengths (K[0] = 0.000000, K[4] = "
            "0.000000): the camera is uncalibrated");
  sensor_msgs::CameraInfo nan = info;
  nan.K[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errorOf([&] { intrinsicsFromCameraInfo(nan, "/ci"); }), "/ci: camera info cx (K[2]) is not finite");
  EXPECT_NE(errorOf([&] { intrinsicsFromCameraInfo(nosize, "/ci"); }).find("/ci: camera info size 0x0"), std::string::npos);
}

TEST(RosConversions, ColourAtTwiceTheDepthResolutionGetsScaledIntrinsics) {
  const Frame f = syntheticFrame(32, 24, 3);
  const auto header = headerOf(f);
  cv::Mat big;
  cv::resize(f.color, big, cv::Size(64, 48), 0, 0, cv::INTER_NEAREST);
  const sensor_msgs::Image d = depthToImage(f.depth, header), c = colorToImage(big, header);
  const Frame out = frameFromImages(d, cameraInfoFromIntrinsics(f.depth_intrinsics, header), &c);
  EXPECT_EQ(out.color.size(), cv::Size(64, 48));
  EXPECT_EQ(out.color_intrinsics, f.depth_intrinsics.resized(64, 48));
  EXPECT_NO_THROW(out.validate());
}

TEST(RosConversions, CloudRoundTripKeepsPointsColourAndEstimatesIntrinsics) {
  Frame f = syntheticFrame(80, 60, 4);
  const sensor_msgs::PointCloud2 cloud = cloudFromFrame(f, headerOf(f));
  EXPECT_EQ(cloud.width, 80u);
  EXPECT_EQ(cloud.height, 60u);
  EXPECT_EQ(cloud.point_step, 16u);
  EXPECT_EQ(cloud.fields.size(), 4u);
  const Frame back = frameFromCloud(cloud, "/camera/depth_registered/points");
  EXPECT_TRUE(sameFloats(back.points, depthToPoints(f.depth, f.depth_intrinsics)));
  EXPECT_TRUE(sameFloats(back.depth, f.depth));
  EXPECT_TRUE(rgbd_people::test::sameBytes(back.color, f.color));
  EXPECT_NEAR(back.depth_intrinsics.fx, f.depth_intrinsics.fx, 1e-3);
  EXPECT_NEAR(back.depth_intrinsics.fy, f.depth_intrinsics.fy, 1e-3);
  EXPECT_NEAR(back.depth_intrinsics.cx, f.depth_intrinsics.cx, 1e-3);
  EXPECT_NEAR(back.depth_intrinsics.cy, f.depth_intrinsics.cy, 1e-3);
  EXPECT_EQ(back.color_intrinsics, back.depth_intrinsics);
  EXPECT_NEAR(back.stamp, f.stamp, 1e-9);
  EXPECT_EQ(back.frame_id, "kinect_optical");

  // Colour of another resolution is resized to the cloud; a cloud without rgb gives no colour.
  Frame hi = f;
  cv::resize(f.color, hi.color, cv::Size(160, 120), 0, 0, cv::INTER_NEAREST);
  hi.color_intrinsics = f.depth_intrinsics.resized(160, 120);
  EXPECT_TRUE(rgbd_people::test::sameBytes(frameFromCloud(cloudFromFrame(hi, headerOf(hi)), "/p").color, f.color));
  sensor_msgs::PointCloud2 xyz = cloud;
  xyz.fields.pop_back();
  EXPECT_FALSE(frameFromCloud(xyz, "/p").hasColor());
}

TEST(RosConversions, CloudWithRgbaBigEndianAndPaddingFields) {
  // A PCL-style XYZRGBA layout: x y z pad rgba pad..., point_step 32, stored big-endian.
  const int w = 20, h = 10;
  const Intrinsics k = Intrinsics::kinectV1().resized(w, h);
  sensor_msgs::PointCloud2 c;
  c.width = w;
  c.height = h;
  c.is_bigendian = 1;
  c.point_step = 32;
  c.row_step = 32 * w + 8;
  for (auto [name, off] : {std::pair{"x", 0}, {"y", 4}, {"z", 8}, {"rgba", 16}}) {
    sensor_msgs::PointField pf;
    pf.name = name;
    pf.offset = static_cast<std::uint32_t>(off);
    pf.datatype = std::string(name) == "rgba" ? sensor_msgs::PointField::UINT32 : sensor_msgs::PointField::FLOAT32;
    pf.count = 1;
    c.fields.push_back(pf);
  }
  c.data.assign(static_cast<std::size_t>(c.row_step) * h, 0);
  auto put = [](std::uint8_t* p, std::uint32_t bits) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(bits >> (24 - 8 * i));
  };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      std::uint8_t* p = c.data.data() + v * c.row_step + u * c.point_step;
      const Eigen::Vector3d q = k.backproject(u, v, 2.0);
      for (int i = 0; i < 3; ++i) {
        const float x = static_cast<float>(q[i]);
        std::uint32_t bits;
        std::memcpy(&bits, &x, 4);
        put(p + 4 * i, bits);
      }
      put(p + 16, 0xff000000u | (static_cast<std::uint32_t>(u) << 16) | (static_cast<std::uint32_t>(v) << 8) | 7u);
    }
  const Frame f = frameFromCloud(c, "/pts");
  EXPECT_NEAR(f.depth_intrinsics.fx, k.fx, 1e-2);
  EXPECT_NEAR(f.depth_intrinsics.cy, k.cy, 1e-2);
  EXPECT_FLOAT_EQ(f.depth.at<float>(5, 7), 2.0f);
  EXPECT_EQ(f.color.at<cv::Vec3b>(5, 7), cv::Vec3b(7, 5, 7));  // B = 7, G = v, R = u
  EXPECT_EQ(f.color.at<cv::Vec3b>(2, 13), cv::Vec3b(7, 2, 13));
}

TEST(RosConversions, BadCloudsGiveOneLineErrors) {
  const Frame f = syntheticFrame(16, 12, 5);
  const sensor_msgs::PointCloud2 good = cloudFromFrame(f, headerOf(f));
  sensor_msgs::PointCloud2 flat = good;
  flat.height = 1;
  flat.width = 192;
  EXPECT_EQ(errorOf([&] { frameFromCloud(flat, "/pts"); }),
            "/pts: unorganized cloud (192x1): a frame needs an organized cloud (height > 1)");
  sensor_msgs::PointCloud2 noz = good;
  noz.fields[2].name = "intensity";
  EXPECT_EQ(errorOf([&] { frameFromCloud(noz, "/pts"); }), "/pts: cloud has no x, y, z fields (fields: x, y, intensity, rgb)");
  sensor_msgs::PointCloud2 dbl = good;
  dbl.fields[0].datatype = sensor_msgs::PointField::FLOAT64;
  EXPECT_EQ(errorOf([&] { frameFromCloud(dbl, "/pts"); }), "/pts: cloud x, y, z must be float32 (datatype 7), found datatype 8");
  sensor_msgs::PointCloud2 cut = good;
  cut.data.resize(cut.data.size() - 1);
  EXPECT_EQ(errorOf([&] { frameFromCloud(cut, "/pts"); }),
            "/pts: cloud data holds 3071 bytes, row_step x height needs 3072 (truncated message)");
  sensor_msgs::PointCloud2 outside = good;
  outside.fields[3].offset = 14;
  EXPECT_EQ(errorOf([&] { frameFromCloud(outside, "/pts"); }), "/pts: cloud field at offset 14 lies outside point_step 16");

  // Too few valid points to estimate intrinsics: an error without fallback, the fallback with one.
  Frame empty = f;
  empty.depth.setTo(kNaN);
  const sensor_msgs::PointCloud2 none = cloudFromFrame(empty, headerOf(empty));
  EXPECT_NE(errorOf([&] { frameFromCloud(none, "/pts"); }).find("/pts: cannot estimate intrinsics from the cloud (0 valid"),
            std::string::npos);
  const Frame fb = frameFromCloud(none, "/pts", Intrinsics::kinectV1());
  EXPECT_EQ(fb.depth_intrinsics, Intrinsics::kinectV1().resized(16, 12));
  EXPECT_EQ(fb.validDepthCount(), 0u);
}

TEST(RosConversions, PosesAndTransformsRoundTrip) {
  Pose p = Pose::Identity();
  p.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
                Eigen::AngleAxisd(-2.9, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  p.translation() = Eigen::Vector3d(1.5, -2.25, 0.8);
  const Pose a = poseFromTransform(transformFromPose(p));
  const Pose b = poseFromPoseMsg(poseMsgFromPose(p));
  EXPECT_TRUE(a.isApprox(p, 1e-12));
  EXPECT_TRUE(b.isApprox(p, 1e-12));
  EXPECT_EQ(a.translation(), p.translation());

  geometry_msgs::Transform t = transformFromPose(p);
  t.rotation.w *= 2;  // not unit: normalised
  t.rotation.x *= 2;
  t.rotation.y *= 2;
  t.rotation.z *= 2;
  EXPECT_TRUE(poseFromTransform(t).isApprox(p, 1e-12));
  geometry_msgs::Transform zero;
  zero.rotation.w = 0;
  EXPECT_EQ(errorOf([&] { poseFromTransform(zero, "/tf world->cam"); }), "/tf world->cam: transform rotation is a zero quaternion");
  geometry_msgs::Pose bad = poseMsgFromPose(p);
  bad.position.y = std::numeric_limits<double>::infinity();
  EXPECT_EQ(errorOf([&] { poseFromPoseMsg(bad, "/odom"); }), "/odom: transform holds a non-finite value");
}

TEST(RosConversions, TimesRoundTripToTheNanosecond) {
  for (double s : {0.0, 1e-9, 0.9999999996, 12.345678901, 1.7e9 + 0.033333333})
    EXPECT_NEAR(toSeconds(toRosTime(s)), s, 1e-9 * std::max(1.0, s * 1e-7)) << s;
  EXPECT_EQ(toRosTime(0.9999999996).sec, 1u);
  EXPECT_EQ(toRosTime(0.9999999996).nsec, 0u);
  EXPECT_EQ(errorOf([] { toRosTime(-0.5, "frame 2"); }), "frame 2: time stamp -0.500000 s is negative (ROS times are >= 0)");
  EXPECT_EQ(errorOf([] { toRosTime(std::nan(""), "frame 2"); }), "frame 2: time stamp is not finite");
}

}  // namespace
}  // namespace rgbd_people
