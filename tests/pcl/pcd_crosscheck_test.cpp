// Cross-check of the project's PCD (and PLY) reader/writer against PCL's own pcl::io (the baseline).
#include <gtest/gtest.h>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <random>

#include "rgbd_people/io/pcd.h"
#include "rgbd_people/io/ply.h"
#include "support/test_support.h"

using namespace rgbd_people;

namespace {

std::uint32_t bitsOf(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

// Every point of `ours` equals PCL's: x, y, z bit for bit (NaN where PCL has NaN), colour exact.
void expectSameAsPcl(const pcl::PointCloud<pcl::PointXYZRGBA>& theirs, const PcdCloud& ours, bool colour = true) {
  ASSERT_EQ(theirs.width, static_cast<std::uint32_t>(ours.width));
  ASSERT_EQ(theirs.height, static_cast<std::uint32_t>(ours.height));
  ASSERT_EQ(theirs.size(), ours.size());
  ASSERT_EQ(ours.hasColor(), colour);
  std::size_t nan_points = 0;
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    const auto& p = theirs[i];
    const auto& q = ours.cloud.xyz[i];
    for (int k = 0; k < 3; ++k) {
      const float a = p.data[k], b = q[k];
      if (std::isnan(a)) {
        ASSERT_TRUE(std::isnan(b)) << "point " << i << " coordinate " << k;
      } else {
        ASSERT_EQ(bitsOf(a), bitsOf(b)) << "point " << i << " coordinate " << k << ": " << a << " vs " << b;
      }
    }
    if (std::isnan(p.z)) ++nan_points;
    if (colour) {
      ASSERT_EQ(p.b, ours.cloud.bgr[i][0]) << "point " << i;
      ASSERT_EQ(p.g, ours.cloud.bgr[i][1]) << "point " << i;
      ASSERT_EQ(p.r, ours.cloud.bgr[i][2]) << "point " << i;
    }
  }
  ::testing::Test::RecordProperty("nan_points", static_cast<int>(nan_points));
}

}  // namespace

TEST(PcdCrossCheck, RealFramesMatchPcl) {
  const char* files[] = {"kinect-negatives/frame_20121214T142255.814212.pcd",
                         "kinect-negatives/frame_20121214T142256.068683.pcd",
                         "kinect-negatives/frame_20121214T142256.332395.pcd", "pcl-five-people/five_people.pcd"};
  // The exact numbers pcd_test.cpp asserts, here derived from PCL's reading of the same files.
  const std::size_t valid[] = {271575, 271395, 271328, 239075};
  const float zmin[] = {0.671000004f, 0.671000004f, 0.666000009f, 1.75900006f};
  const float zmax[] = {1.71300006f, 1.73100007f, 1.71300006f, 9.75700092f};
  for (int f = 0; f < 4; ++f) {
    SCOPED_TRACE(files[f]);
    if (!test::haveSharedData(files[f])) GTEST_SKIP() << "../shared/data/" << files[f] << " is absent";
    const std::string path = test::sharedData(files[f]);
    pcl::PointCloud<pcl::PointXYZRGBA> theirs;
    ASSERT_EQ(pcl::io::loadPCDFile<pcl::PointXYZRGBA>(path, theirs), 0);
    const PcdCloud ours = readPcdFile(path);
    expectSameAsPcl(theirs, ours);
    std::size_t n = 0;
    float lo = INFINITY, hi = -INFINITY;
    for (const auto& p : theirs) {
      if (!std::isfinite(p.z) || p.z <= 0) continue;
      ++n;
      lo = std::min(lo, p.z);
      hi = std::max(hi, p.z);
    }
    EXPECT_EQ(n, valid[f]);
    EXPECT_EQ(lo, zmin[f]);
    EXPECT_EQ(hi, zmax[f]);
    // PCL's VIEWPOINT agrees with ours too.
    const Eigen::Quaterniond q(ours.viewpoint.rotation());
    EXPECT_NEAR(std::abs(q.dot(theirs.sensor_orientation_.cast<double>())), 1.0, 1e-9);
    EXPECT_EQ(theirs.sensor_origin_.head<3>().cast<double>(), ours.viewpoint.translation());
  }
}

class PcdWrittenForPcl : public ::testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdWrittenForPcl, PclReadsWhatWeWrite) {
  // A 16x12 organized cloud with NaN holes, colour and a viewpoint.
  Frame frame;
  frame.points.create(12, 16, CV_32FC3);
  frame.color.create(12, 16, CV_8UC3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> coord(-3.f, 3.f);
  for (int v = 0; v < 12; ++v)
    for (int u = 0; u < 16; ++u) {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      frame.points.at<cv::Vec3f>(v, u) =
          (u * v) % 5 == 2 ? cv::Vec3f(nan, nan, nan) : cv::Vec3f(coord(rng), coord(rng), 0.2f + std::abs(coord(rng)));
      frame.color.at<cv::Vec3b>(v, u) = cv::Vec3b(uint8_t(rng()), uint8_t(rng()), uint8_t(rng()));
    }
  frame.points.at<cv::Vec3f>(0, 0) = cv::Vec3f(1e-30f, 3.0e38f, 1.0f / 3.0f);
  Pose pose = Pose::Identity();
  pose.translate(Eigen::Vector3d(1, 2, 3));
  pose.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  PcdCloud cloud_out = frameToPcd(frame);
  cloud_out.viewpoint = pose;  // VIEWPOINT is carried by PcdCloud, not by Frame::sensor_pose
  const std::string path = test::tempDir() + "/ours.pcd";
  writePcd(path, cloud_out, GetParam());

  pcl::PointCloud<pcl::PointXYZRGBA> theirs;
  ASSERT_EQ(pcl::io::loadPCDFile<pcl::PointXYZRGBA>(path, theirs), 0);
  expectSameAsPcl(theirs, frameToPcd(frame));
  for (const auto& p : theirs) EXPECT_EQ(p.a, 255);
  EXPECT_TRUE(theirs.sensor_origin_.head<3>().cast<double>().isApprox(pose.translation(), 1e-6));
  EXPECT_NEAR(std::abs(theirs.sensor_orientation_.cast<double>().dot(Eigen::Quaterniond(pose.rotation()))), 1.0, 1e-6);

  // And the other way: PCL writes, we read.
  const std::string back = test::tempDir() + "/pcl.pcd";
  pcl::PCDWriter writer;
  int written = -1;
  if (GetParam() == PcdEncoding::Ascii) written = writer.writeASCII(back, theirs, 9);
  if (GetParam() == PcdEncoding::Binary) written = writer.writeBinary(back, theirs);
  if (GetParam() == PcdEncoding::BinaryCompressed) written = writer.writeBinaryCompressed(back, theirs);
  ASSERT_EQ(written, 0);
  const PcdCloud ours = readPcdFile(back);
  EXPECT_EQ(ours.encoding, GetParam());
  expectSameAsPcl(theirs, ours);
}

TEST(PcdCrossCheck, PclXyzRgbFloatPackedColour) {
  // pcl::PointXYZRGB has a float `rgb` field; PCL's ascii writer stores its bits as an integer.
  pcl::PointCloud<pcl::PointXYZRGB> cloud(4, 3);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud[i].x = 0.5f * i;
    cloud[i].y = -0.25f * i;
    cloud[i].z = 1.0f + i;
    cloud[i].r = uint8_t(10 * i);
    cloud[i].g = uint8_t(255 - i);
    cloud[i].b = uint8_t(3 * i + 1);
  }
  const std::string dir = test::tempDir();
  pcl::PCDWriter writer;
  ASSERT_EQ(writer.writeASCII(dir + "/a.pcd", cloud), 0);
  ASSERT_EQ(writer.writeBinaryCompressed(dir + "/c.pcd", cloud), 0);
  for (const char* name : {"/a.pcd", "/c.pcd"}) {
    SCOPED_TRACE(name);
    const PcdCloud ours = readPcdFile(dir + name);
    ASSERT_EQ(ours.size(), cloud.size());
    ASSERT_TRUE(ours.hasColor());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      EXPECT_EQ(ours.cloud.xyz[i], Eigen::Vector3f(cloud[i].x, cloud[i].y, cloud[i].z));
      EXPECT_EQ(ours.cloud.bgr[i], cv::Vec3b(cloud[i].b, cloud[i].g, cloud[i].r));
    }
    const Frame f = pcdToFrame(ours);
    EXPECT_EQ(f.color.at<cv::Vec3b>(2, 3), cv::Vec3b(cloud.at(3, 2).b, cloud.at(3, 2).g, cloud.at(3, 2).r));
  }
}

INSTANTIATE_TEST_SUITE_P(Encodings, PcdWrittenForPcl,
                         ::testing::Values(PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed),
                         [](const auto& info) { return std::string(pcdEncodingName(info.param)); });

// Labelled clouds (the long-term body models): PCL's PointXYZRGBL reads our PCD and PLY files, and we
// read PCL's.
TEST(PcdCrossCheck, LabelledCloudsBothWays) {
  PointCloudXYZRGB c;
  for (int i = 0; i < 50; ++i) {
    c.xyz.emplace_back(0.01f * i, -0.5f + 0.003f * i, 2.0f - 0.007f * i);
    c.bgr.emplace_back(uint8_t(5 * i), uint8_t(255 - 3 * i), uint8_t(i));
    c.label.push_back(std::uint32_t(i % 21));
  }
  const std::string dir = test::tempDir();
  PcdCloud pcd;
  pcd.cloud = c;
  pcd.width = 50;
  pcd.height = 1;
  pcd.comments = {"a comment"};
  writePcd(dir + "/labelled.pcd", pcd, PcdEncoding::Binary);
  PlyCloud ply;
  ply.cloud = c;
  writePly(dir + "/labelled.ply", ply);
  pcl::PointCloud<pcl::PointXYZRGBL> from_pcd, from_ply;
  ASSERT_EQ(pcl::io::loadPCDFile(dir + "/labelled.pcd", from_pcd), 0);
  ASSERT_EQ(pcl::io::loadPLYFile(dir + "/labelled.ply", from_ply), 0);
  for (const auto* theirs : {&from_pcd, &from_ply}) {
    ASSERT_EQ(theirs->size(), c.xyz.size());
    for (std::size_t i = 0; i < c.xyz.size(); ++i) {
      const auto& p = (*theirs)[i];
      EXPECT_EQ(Eigen::Vector3f(p.x, p.y, p.z), c.xyz[i]) << i;
      EXPECT_EQ(cv::Vec3b(p.b, p.g, p.r), c.bgr[i]) << i;
      EXPECT_EQ(p.label, c.label[i]) << i;
    }
  }
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(dir + "/pcl_labelled.pcd", from_pcd), 0);
  ASSERT_EQ(pcl::io::savePLYFileBinary(dir + "/pcl_labelled.ply", from_pcd), 0);
  ASSERT_EQ(pcl::io::savePLYFileASCII(dir + "/pcl_labelled_ascii.ply", from_pcd), 0);
  const PcdCloud back_pcd = readPcdFile(dir + "/pcl_labelled.pcd");
  EXPECT_EQ(back_pcd.cloud.xyz, c.xyz);
  EXPECT_EQ(back_pcd.cloud.bgr, c.bgr);
  EXPECT_EQ(back_pcd.cloud.label, c.label);
  for (const char* name : {"/pcl_labelled.ply", "/pcl_labelled_ascii.ply"}) {
    SCOPED_TRACE(name);
    const PlyCloud back = readPlyFile(dir + name);
    ASSERT_EQ(back.cloud.xyz.size(), c.xyz.size());
    for (std::size_t i = 0; i < c.xyz.size(); ++i) {
      EXPECT_NEAR((back.cloud.xyz[i] - c.xyz[i]).norm(), 0.0f, 1e-6f) << i;  // PCL's ascii writes rounded floats
      EXPECT_EQ(back.cloud.label[i], c.label[i]) << i;
    }
    if (!back.cloud.bgr.empty()) {
      EXPECT_EQ(back.cloud.bgr, c.bgr);
    }
  }
}
