// Tests of the PCD reader/writer (docs/formats-pcd.md).
#include "rgbd_people/io/options.h"
#include "rgbd_people/io/pcd.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

const float kNaNf = std::numeric_limits<float>::quiet_NaN();

// A small organized cloud with NaN holes, awkward float values and colour.
Frame makeFrame(int width = 8, int height = 6, bool colour = true) {
  Frame f;
  f.source = "generated";
  f.points.create(height, width, CV_32FC3);
  if (colour) f.color.create(height, width, CV_8UC3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-2.f, 2.f);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      cv::Vec3f p(coord(rng), coord(rng), 0.5f + std::abs(coord(rng)));
      if ((u + 2 * v) % 7 == 3) p = cv::Vec3f(kNaNf, kNaNf, kNaNf);
      f.points.at<cv::Vec3f>(v, u) = p;
      if (colour) f.color.at<cv::Vec3b>(v, u) = cv::Vec3b(uint8_t(u * 31), uint8_t(v * 40 + 1), uint8_t(255 - u * v));
    }
  // Values that an inexact text format would not round-trip.
  f.points.at<cv::Vec3f>(0, 0) = cv::Vec3f(1e-38f, -3.4028235e38f, 0.1f);
  f.points.at<cv::Vec3f>(0, 1) = cv::Vec3f(-0.0f, 16777217.0f, 1.0f / 3.0f);
  f.points.at<cv::Vec3f>(0, 2) = cv::Vec3f(1.17549435e-38f, 2.0f, -1.5f);  // z < 0: depth NaN
  f.depth_intrinsics = Intrinsics::kinectV1().resized(width, height);
  f.color_intrinsics = f.depth_intrinsics;
  return f;
}

bool sameBits(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  std::uint32_t x, y;
  std::memcpy(&x, &a, 4);
  std::memcpy(&y, &b, 4);
  return x == y;
}

void expectSamePoints(const cv::Mat& a, const cv::Mat& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.type(), CV_32FC3);
  ASSERT_EQ(b.type(), CV_32FC3);
  for (int v = 0; v < a.rows; ++v)
    for (int u = 0; u < a.cols; ++u)
      for (int c = 0; c < 3; ++c)
        ASSERT_TRUE(sameBits(a.at<cv::Vec3f>(v, u)[c], b.at<cv::Vec3f>(v, u)[c]))
            << "pixel (" << u << ", " << v << ") channel " << c << ": " << a.at<cv::Vec3f>(v, u)[c] << " vs "
            << b.at<cv::Vec3f>(v, u)[c];
}

std::string writeBytes(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// Expects parsePcd(bytes) to throw a one-line Error naming `source` and containing `phrase`.
void expectPcdError(const std::string& bytes, const std::string& phrase, const std::string& source = "bad.pcd") {
  try {
    parsePcd(bytes, source);
    FAIL() << "no error; expected one about: " << phrase;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.source(), source);
    EXPECT_EQ(what.rfind(source + ": ", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find(phrase), std::string::npos) << "message: " << what << "\nexpected: " << phrase;
  }
}

const char* kHeaderXYZ =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";

struct RealFrame {
  const char* file;
  std::size_t valid;
  float zmin, zmax;
  long colour_checksum;  // sum of b + 2 g + 3 r over all pixels
  double stamp;          // 0 when the name holds none
  bool flipped_viewpoint;
  double cx, cy;         // what the estimated intrinsics must be near
};

// Measured once with this reader and cross-checked point by point against PCL (tests/pcl).
const RealFrame kRealFrames[] = {
    {"kinect-negatives/frame_20121214T142255.814212.pcd", 271575, 0.671000004f, 1.71300006f, 126183204, 1355494975.814212, true, 320, 240},
    {"kinect-negatives/frame_20121214T142256.068683.pcd", 271395, 0.671000004f, 1.73100007f, 125520379, 1355494976.068683, true, 320, 240},
    {"kinect-negatives/frame_20121214T142256.332395.pcd", 271328, 0.666000009f, 1.71300006f, 125072122, 1355494976.332395, true, 320, 240},
    {"pcl-five-people/five_people.pcd", 239075, 1.75900006f, 9.75700092f, 207941016, 0.0, false, 319.5, 239.5},
};

}  // namespace

// ---- round trips -----------------------------------------------------------------------------

class PcdRoundTrip : public ::testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdRoundTrip, OrganizedCloudWithNaNsAndColourIsExact) {
  const std::string dir = test::tempDir();
  Frame in = makeFrame();
  Pose pose = Pose::Identity();
  pose.translate(Eigen::Vector3d(0.5, -1.25, 2.0));
  in.sensor_pose = pose;  // a world pose is not written into VIEWPOINT
  const std::string path = dir + "/cloud.pcd";
  writePcd(path, in, GetParam());

  const PcdCloud cloud = readPcdFile(path);
  EXPECT_EQ(cloud.encoding, GetParam());
  EXPECT_EQ(cloud.width, 8);
  EXPECT_EQ(cloud.height, 6);
  ASSERT_EQ(cloud.fields.size(), 4u);
  EXPECT_EQ(cloud.fields[3].name, "rgba");

  const Frame out = pcdToFrame(cloud);
  expectSamePoints(out.points, in.points);
  ASSERT_EQ(out.color.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(out.color, in.color, cv::NORM_INF), 0.0);
  // depth = z where z > 0, NaN elsewhere.
  ASSERT_EQ(out.depth.type(), CV_32FC1);
  std::size_t valid = 0;
  for (int v = 0; v < 6; ++v)
    for (int u = 0; u < 8; ++u) {
      const float z = in.points.at<cv::Vec3f>(v, u)[2];
      const float d = out.depth.at<float>(v, u);
      if (std::isfinite(z) && z > 0) {
        EXPECT_EQ(d, z);
        ++valid;
      } else {
        EXPECT_TRUE(std::isnan(d)) << u << "," << v;
      }
    }
  EXPECT_EQ(out.validDepthCount(), valid);
  EXPECT_EQ(valid, 48u - 7u - 1u);  // 7 NaN holes, one negative z
  EXPECT_TRUE(cloud.viewpoint.matrix().isIdentity(0.0));
  EXPECT_FALSE(out.sensor_pose.has_value());
  // 48 points are too few to estimate intrinsics: the Kinect v1 defaults scaled to 8x6.
  EXPECT_EQ(out.depth_intrinsics, Intrinsics::kinectV1().resized(8, 6));
  EXPECT_EQ(out.color_intrinsics, out.depth_intrinsics);
  EXPECT_NO_THROW(out.validate());
  // Writing again what was read gives the same bytes.
  const std::string path2 = dir + "/again.pcd";
  Frame again = out;
  writePcd(path2, again, GetParam());
  EXPECT_EQ(readFile(path2), readFile(path));
}

TEST_P(PcdRoundTrip, CloudWithoutColourHasNoColour) {
  const std::string dir = test::tempDir();
  const Frame in = makeFrame(5, 4, false);
  writePcd(dir + "/c.pcd", in, GetParam());
  const PcdCloud cloud = readPcdFile(dir + "/c.pcd");
  EXPECT_FALSE(cloud.hasColor());
  EXPECT_EQ(cloud.fields.size(), 3u);
  const Frame out = pcdToFrame(cloud);
  EXPECT_TRUE(out.color.empty());
  expectSamePoints(out.points, in.points);
  EXPECT_FALSE(out.sensor_pose.has_value());
}

TEST_P(PcdRoundTrip, UnorganizedCloudReadsAsPointsButNotAsFrame) {
  PcdCloud c;
  c.source = "flat";
  c.width = 5;
  c.height = 1;
  c.fields = {{"x", 4, 'F', 1}, {"y", 4, 'F', 1}, {"z", 4, 'F', 1}, {"rgba", 4, 'U', 1}};
  for (int i = 0; i < 5; ++i) {
    c.cloud.xyz.emplace_back(0.25f * i, -1.0f * i, i == 2 ? kNaNf : 1.0f + i);
    c.cloud.bgr.emplace_back(uint8_t(i), uint8_t(10 * i), uint8_t(200 + i));
  }
  const PcdCloud back = parsePcd(encodePcd(c, GetParam()), "flat.pcd");
  EXPECT_FALSE(back.organized());
  ASSERT_EQ(back.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(sameBits(back.cloud.xyz[i][k], c.cloud.xyz[i][k]));
    EXPECT_EQ(back.cloud.bgr[i], c.cloud.bgr[i]);
  }
  try {
    pcdToFrame(back);
    FAIL() << "an unorganized cloud became a frame";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("flat.pcd: unorganized cloud"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Encodings, PcdRoundTrip,
                         ::testing::Values(PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed),
                         [](const auto& info) { return std::string(pcdEncodingName(info.param)); });

TEST(Pcd, DepthOnlyFrameIsBackProjected) {
  Frame f;
  f.source = "depth";
  f.depth = cv::Mat(4, 4, CV_32FC1, cv::Scalar(2.0f));
  f.depth.at<float>(1, 1) = kNaNf;
  f.depth_intrinsics = Intrinsics::kinectV1().resized(4, 4);
  const PcdCloud c = frameToPcd(f);
  ASSERT_EQ(c.size(), 16u);
  const Eigen::Vector3d expected = f.depth_intrinsics.backproject(3, 2, 2.0);
  EXPECT_NEAR(c.cloud.xyz[2 * 4 + 3].x(), expected.x(), 1e-6);
  EXPECT_NEAR(c.cloud.xyz[2 * 4 + 3].y(), expected.y(), 1e-6);
  EXPECT_EQ(c.cloud.xyz[2 * 4 + 3].z(), 2.0f);
  EXPECT_TRUE(std::isnan(c.cloud.xyz[1 * 4 + 1].z()));
}

TEST(Pcd, WriterRejectsMismatchedColour) {
  Frame f = makeFrame();
  f.color = cv::Mat(3, 3, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_THROW(frameToPcd(f), Error);
  Frame empty;
  EXPECT_THROW(frameToPcd(empty), Error);
}

// ---- LZF -------------------------------------------------------------------------------------

TEST(Lzf, RoundTripsAndUsesBackReferences) {
  std::mt19937 rng(3);
  std::string random(5000, '\0');
  for (char& c : random) c = static_cast<char>(rng());
  std::string repetitive;
  for (int i = 0; i < 4000; ++i) repetitive += "abcabcabd"[i % 9];
  std::string runs(70000, 'z');  // longer than the 8 KiB window and the 264-byte match limit
  for (std::size_t i = 0; i < runs.size(); i += 1000) runs[i] = 'q';
  for (const std::string* s : {&random, &repetitive, &runs}) {
    const std::string packed = lzfCompress(*s);
    EXPECT_EQ(lzfDecompress(packed, s->size(), "t"), *s);
  }
  EXPECT_EQ(lzfCompress(""), "");
  EXPECT_EQ(lzfDecompress("", 0, "t"), "");
  EXPECT_EQ(lzfDecompress(lzfCompress("ab"), 2, "t"), "ab");
  // Literal-only output would be larger than the input; back-references make these tiny.
  EXPECT_LT(lzfCompress(repetitive).size(), repetitive.size() / 20);
  EXPECT_LT(lzfCompress(runs).size(), runs.size() / 50);
  EXPECT_LE(lzfCompress(random).size(), random.size() + random.size() / 32 + 1);
  // A hand-made stream: literal "abc", then a back-reference of 6 bytes 3 back -> "abcabcabc".
  const std::string stream = std::string("\x02" "abc", 4) + std::string("\x80\x02", 2);
  EXPECT_EQ(lzfDecompress(stream, 9, "t"), "abcabcabc");
  EXPECT_EQ(lzfCompress("abcabcabc"), stream);
}

TEST(Lzf, GarbageIsAnError) {
  // Back-reference before the start of the output.
  EXPECT_THROW(lzfDecompress(std::string("\x20\x05", 2), 3, "g"), Error);
  // Literal run past the end of the input.
  EXPECT_THROW(lzfDecompress(std::string("\x05" "ab", 3), 6, "g"), Error);
  // Back-reference cut off.
  EXPECT_THROW(lzfDecompress(std::string("\x00" "a\xe0", 3), 20, "g"), Error);
  // Wrong announced size, either way.
  EXPECT_THROW(lzfDecompress(lzfCompress("hello hello hello"), 16, "g"), Error);
  EXPECT_THROW(lzfDecompress(lzfCompress("hello hello hello"), 18, "g"), Error);
}

// ---- header and data errors ------------------------------------------------------------------

TEST(PcdErrors, MissingFile) {
  const std::string path = test::tempDir() + "/nothing_here.pcd";
  try {
    readPcdFile(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.source(), path);
  }
  EXPECT_THROW(PcdSource(path, {}), Error);
}

TEST(PcdErrors, TruncatedBinary) {
  const std::string bytes = encodePcd(frameToPcd(makeFrame()), PcdEncoding::Binary);
  expectPcdError(bytes.substr(0, bytes.size() - 1), "truncated: header says 48 points of 16 bytes (768 bytes) but binary DATA holds 767 bytes");
  expectPcdError(bytes.substr(0, bytes.find("DATA binary") + 12), "binary DATA holds 0 bytes");
}

TEST(PcdErrors, TruncatedCompressed) {
  const std::string bytes = encodePcd(frameToPcd(makeFrame()), PcdEncoding::BinaryCompressed);
  expectPcdError(bytes.substr(0, bytes.size() - 10), "truncated: binary_compressed DATA announces");
  const std::size_t data = bytes.find("binary_compressed\n") + 18;
  expectPcdError(bytes.substr(0, data + 5), "less than its 8-byte size header");
}

TEST(PcdErrors, PointsInconsistentWithWidthTimesHeight) {
  std::string bytes = encodePcd(frameToPcd(makeFrame()), PcdEncoding::Binary);
  bytes.replace(bytes.find("POINTS 48"), 9, "POINTS 47");
  expectPcdError(bytes, "header says POINTS 47 but WIDTH x HEIGHT = 8 x 6 = 48");
}

TEST(PcdErrors, UnknownDataKind) {
  expectPcdError(std::string(kHeaderXYZ) + "DATA binary_lz4\n", "unknown DATA kind 'binary_lz4'");
}

TEST(PcdErrors, NonNumericAsciiValue) {
  expectPcdError(std::string(kHeaderXYZ) + "DATA ascii\n1 2 3\n4 five 6\n", "ascii line 13: 'five' is not a valid F4 value (field 'y')");
  expectPcdError(std::string(kHeaderXYZ) + "DATA ascii\n1 2 3\n4 5\n", "ascii line 13: 2 values but the header needs 3");
  expectPcdError(std::string(kHeaderXYZ) + "DATA ascii\n1 2 3\n", "truncated: ascii DATA holds 1 points but the header says 2");
  expectPcdError(std::string(kHeaderXYZ) + "DATA ascii\n1 2 3\n4 5 6\n7 8 9\n", "more data lines than the 2 POINTS");
  expectPcdError(std::string(kHeaderXYZ) + "DATA ascii\n1 2 3\n4 5 1e999\n", "'1e999' is not a valid F4 value");
}

TEST(PcdErrors, MissingXYZ) {
  expectPcdError(
      "VERSION 0.7\nFIELDS x y intensity\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
      "the cloud has no z field");
  expectPcdError("VERSION 0.7\nFIELDS rgb\nSIZE 4\nTYPE F\nCOUNT 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1\n",
              "the cloud has no x, y, z field");
}

TEST(PcdErrors, InconsistentHeaders) {
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
              "header lists 3 FIELDS but 2 SIZE values");
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
              "header lists 3 FIELDS but 2 COUNT values");
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
              "field 'z': SIZE '3' is not 1, 2, 4 or 8");
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
              "a float (TYPE F) must have SIZE 4 or 8");
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F X\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
              "TYPE 'X' is not F, U or I");
  expectPcdError("VERSION 0.7\nFIELDS x y x\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
              "field 'x': appears twice");
  expectPcdError("VERSION 0.7\nWIDTH 1\nWIDTH 1\n", "appears twice");
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n", "the header has no POINTS line");
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n", "the header has no DATA line");
  expectPcdError("VERSION 0.5\n", "unsupported version '0.5'");
  expectPcdError("VERSION 0.7\nFOO 1\n", "unknown keyword 'FOO'");
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -1\n", "'-1' is not a non-negative integer");
  expectPcdError(
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4294967296\nHEIGHT 4294967296\nPOINTS 0\nDATA binary\n",
      "is absurdly large");
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA binary\n", "the cloud is empty");
  expectPcdError(
      "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 100000\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n",
      "COUNT '100000' is not between 1 and 65536");
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 2 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n",
              "the quaternion is not of unit length");
  expectPcdError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 nan 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n",
              "'nan' is not a finite number");
  expectPcdError("VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 2\nTYPE F F F U\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 4\n",
              "colour field 'rgb' must have SIZE 4");
  expectPcdError("", "no DATA line");
  expectPcdError(std::string("\x89PNG\r\n\x1a\n", 8), "unknown keyword '?PNG'");
}

TEST(PcdErrors, CompressedSizesChecked) {
  std::string bytes = encodePcd(frameToPcd(makeFrame()), PcdEncoding::BinaryCompressed);
  const std::size_t data = bytes.find("binary_compressed\n") + 18;
  std::string wrong = bytes;
  wrong[data + 4] = static_cast<char>(wrong[data + 4] + 1);  // uncompressed size 769
  expectPcdError(wrong, "announces 769 uncompressed bytes but 48 points of 16 bytes need 768");
  // A huge cloud announced with a tiny payload: rejected before allocating.
  const std::string huge =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 16384\nHEIGHT 16384\nPOINTS 268435456\nDATA binary_compressed\n" +
      std::string("\x04\x00\x00\x00\x00\x00\x00\xc0\x00\x00\x00\x00", 12);
  expectPcdError(huge, "cannot expand to");
}

TEST(PcdErrors, LzfGarbageInAFile) {
  std::string bytes = encodePcd(frameToPcd(makeFrame()), PcdEncoding::BinaryCompressed);
  const std::size_t data = bytes.find("binary_compressed\n") + 18 + 8;
  // Replace the payload's first control byte by a back-reference into nothing.
  bytes[data] = '\xe0';
  expectPcdError(bytes, "LZF data corrupt: ");
  // Random bytes of the announced length.
  std::string garbage = bytes;
  std::mt19937 rng(11);
  for (std::size_t i = data; i < garbage.size(); ++i) garbage[i] = static_cast<char>(rng());
  expectPcdError(garbage, "LZF data corrupt: ");
}

TEST(PcdErrors, EmptyFolder) {
  const std::string dir = test::tempDir();
  writeBytes(dir, "not_a_cloud.txt", "hello");
  try {
    PcdSource source(dir, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), dir + ": the folder holds no .pcd file");
  }
}

// ---- other layouts -----------------------------------------------------------------------------

TEST(Pcd, GenericTypesAndExtraFields) {
  // x as F8, y as I2, z as U1, an ignored 2-element field and padding; binary point-major layout.
  std::string bytes =
      "VERSION .7\nFIELDS normal _ x y z rgb\nSIZE 4 1 8 2 1 4\nTYPE F U F I U F\nCOUNT 2 3 1 1 1 1\nWIDTH 1\nHEIGHT 2\nPOINTS 2\nDATA binary\n";
  auto put = [&](auto v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (int i = 0; i < 2; ++i) {
    put(9.f);
    put(9.f);
    bytes.append("\x01\x02\x03", 3);
    put(i == 0 ? 1.25 : -2.5);
    put(static_cast<std::int16_t>(i == 0 ? -7 : 300));
    put(static_cast<std::uint8_t>(i == 0 ? 3 : 250));
    put(static_cast<std::uint32_t>(0xff102030u + i));  // float-packed rgb: R 0x10, G 0x20, B 0x30(+i)
  }
  const PcdCloud c = parsePcd(bytes, "generic.pcd");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.cloud.xyz[0], Eigen::Vector3f(1.25f, -7.f, 3.f));
  EXPECT_EQ(c.cloud.xyz[1], Eigen::Vector3f(-2.5f, 300.f, 250.f));
  EXPECT_EQ(c.cloud.bgr[0], cv::Vec3b(0x30, 0x20, 0x10));
  EXPECT_EQ(c.cloud.bgr[1], cv::Vec3b(0x31, 0x20, 0x10));
  EXPECT_TRUE(c.organized());
}

TEST(Pcd, AsciiFloatPackedRgbBothSpellings) {
  // PCL writes a float `rgb` as the integer of its bits; other tools write the float itself.
  const std::uint32_t bits = 0x00ff8040u;  // R 255, G 128, B 64
  float as_float;
  std::memcpy(&as_float, &bits, 4);
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, as_float).ptr;
  const std::string header =
      "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n";
  const PcdCloud c = parsePcd(header + "1 2 3 " + std::to_string(bits) + "\r\n\n  nan nan nan " + std::string(text, end) + "\n", "rgb.pcd");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.cloud.bgr[0], cv::Vec3b(64, 128, 255));
  EXPECT_EQ(c.cloud.bgr[1], cv::Vec3b(64, 128, 255));
  EXPECT_TRUE(std::isnan(c.cloud.xyz[1].x()));
  EXPECT_EQ(c.encoding, PcdEncoding::Ascii);
}

TEST(Pcd, AsciiIntegerRangesChecked) {
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 1\nTYPE F F U\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n";
  EXPECT_EQ(parsePcd(header + "1 2 255\n", "u.pcd").cloud.xyz[0].z(), 255.f);
  expectPcdError(header + "1 2 256\n", "'256' is not a valid U1 value");
  expectPcdError(header + "1 2 -1\n", "'-1' is not a valid U1 value");
}

TEST(Pcd, IntrinsicsOverrideAndFallback) {
  const PcdCloud c = frameToPcd(makeFrame());
  SourceOptions options;
  Intrinsics k = Intrinsics::kinectV1();
  k.fx = 500;
  options.intrinsics = k;
  EXPECT_EQ(pcdToFrame(c, options).depth_intrinsics, k.resized(8, 6));
  options.intrinsics->fx = -1;
  EXPECT_THROW(pcdToFrame(c, options), Error);
  SourceOptions scaled;
  scaled.io.kinect_fx = 600;
  EXPECT_EQ(pcdToFrame(c, scaled).depth_intrinsics.fx, 600.0 * 8 / 640);
}

TEST(Pcd, IntrinsicsEstimatedFromAPinholeCloud) {
  // 40x30 cloud made by back-projection: estimation recovers the intrinsics.
  Intrinsics k;
  k.fx = 50;
  k.fy = 52;
  k.cx = 19.25;
  k.cy = 14.75;
  k.width = 40;
  k.height = 30;
  Frame f;
  f.depth = cv::Mat(30, 40, CV_32FC1, cv::Scalar(1.5f));
  f.depth_intrinsics = k;
  const Frame out = pcdToFrame(parsePcd(encodePcd(frameToPcd(f), PcdEncoding::Binary), "pinhole.pcd"), {}, 3);
  EXPECT_NEAR(out.depth_intrinsics.fx, 50, 1e-3);
  EXPECT_NEAR(out.depth_intrinsics.fy, 52, 1e-3);
  EXPECT_NEAR(out.depth_intrinsics.cx, 19.25, 1e-3);
  EXPECT_NEAR(out.depth_intrinsics.cy, 14.75, 1e-3);
  EXPECT_EQ(out.index, 3);
  EXPECT_DOUBLE_EQ(out.stamp, 3 * IoOptions().default_frame_period);  // no stamp in the name
}

// ---- stamps ----------------------------------------------------------------------------------

TEST(Pcd, StampsFromGrabberNames) {
  // 2012-12-14T14:22:55Z = 1355494975 s.
  EXPECT_DOUBLE_EQ(*pcdStampFromName("/data/frame_20121214T142255.814212.pcd"), 1355494975.814212);
  EXPECT_DOUBLE_EQ(*pcdStampFromName("frame_19700101T000000.pcd"), 0.0);
  EXPECT_DOUBLE_EQ(*pcdStampFromName("cloud_20000229T235959.5.pcd"), 951868799.5);
  EXPECT_FALSE(pcdStampFromName("five_people.pcd").has_value());
  EXPECT_FALSE(pcdStampFromName("frame_20121314T142255.814212.pcd").has_value());  // month 13
  EXPECT_FALSE(pcdStampFromName("frame_20010229T000000.pcd").has_value());         // not a leap year
  EXPECT_FALSE(pcdStampFromName("20121214T142255/cloud.pcd").has_value());         // folders ignored
}

// ---- the real frames ---------------------------------------------------------------------------

TEST(PcdReal, KnownFrames) {
  for (const RealFrame& r : kRealFrames) {
    SCOPED_TRACE(r.file);
    if (!test::haveSharedData(r.file)) GTEST_SKIP() << "../shared/data/" << r.file << " is absent";
    const PcdCloud cloud = readPcdFile(test::sharedData(r.file));
    EXPECT_EQ(cloud.encoding, PcdEncoding::BinaryCompressed);
    ASSERT_EQ(cloud.width, 640);
    ASSERT_EQ(cloud.height, 480);
    ASSERT_TRUE(cloud.hasColor());
    const Frame f = pcdToFrame(cloud);
    EXPECT_NO_THROW(f.validate());
    EXPECT_EQ(f.validDepthCount(), r.valid);
    double zmin, zmax;
    cv::minMaxLoc(f.depth, &zmin, &zmax, nullptr, nullptr, f.depth == f.depth);  // NaN != NaN
    EXPECT_EQ(static_cast<float>(zmin), r.zmin);
    EXPECT_EQ(static_cast<float>(zmax), r.zmax);
    long checksum = 0;
    for (const auto& c : cloud.cloud.bgr) checksum += c[0] + 2 * c[1] + 3 * c[2];
    EXPECT_EQ(checksum, r.colour_checksum);
    // Missing points are NaN in all three coordinates, present ones have z > 0.
    std::size_t nan_points = 0;
    for (const auto& p : cloud.cloud.xyz) {
      if (std::isnan(p.z())) {
        EXPECT_TRUE(std::isnan(p.x()) && std::isnan(p.y()));
        ++nan_points;
      }
    }
    EXPECT_EQ(nan_points, 640u * 480u - r.valid);
    EXPECT_NEAR(f.depth_intrinsics.fx, 525, 1.0);
    EXPECT_NEAR(f.depth_intrinsics.fy, 525, 1.0);
    EXPECT_NEAR(f.depth_intrinsics.cx, r.cx, 0.1);
    EXPECT_NEAR(f.depth_intrinsics.cy, r.cy, 0.1);
    EXPECT_NEAR(f.depth_intrinsics.cx, 319.5, 1.0);
    EXPECT_NEAR(f.depth_intrinsics.cy, 239.5, 1.0);
    EXPECT_EQ(f.stamp, r.stamp);
    EXPECT_FALSE(f.sensor_pose.has_value());  // VIEWPOINT is never taken as a world pose
    EXPECT_EQ(cloud.viewpoint.matrix().isIdentity(0.0), !r.flipped_viewpoint);
    if (r.flipped_viewpoint) {
      // VIEWPOINT 0 0 0 0 1 0 0: 180 degrees about x (PCL's OpenNI grabber of 2012).
      const Eigen::Matrix3d expected = Eigen::Vector3d(1, -1, -1).asDiagonal();
      EXPECT_TRUE(cloud.viewpoint.linear().isApprox(expected, 1e-12));
      EXPECT_EQ(cloud.viewpoint.translation(), Eigen::Vector3d::Zero());
    }
  }
}

TEST(PcdReal, ReEncodingKeepsEveryPoint) {
  const char* file = "pcl-five-people/five_people.pcd";
  RGBDP_REQUIRE_SHARED(file);
  const PcdCloud original = readPcdFile(test::sharedData(file));
  for (PcdEncoding e : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    SCOPED_TRACE(pcdEncodingName(e));
    const std::string bytes = encodePcd(original, e);
    if (e == PcdEncoding::BinaryCompressed) {
      EXPECT_LT(bytes.size(), 640u * 480u * 16u * 3 / 4);
    }
    const PcdCloud back = parsePcd(bytes, "re-encoded.pcd");
    ASSERT_EQ(back.size(), original.size());
    for (std::size_t i = 0; i < back.size(); ++i)
      for (int k = 0; k < 3; ++k) ASSERT_TRUE(sameBits(back.cloud.xyz[i][k], original.cloud.xyz[i][k])) << i;
    EXPECT_EQ(back.cloud.bgr, original.cloud.bgr);
  }
}

TEST(PcdReal, FolderSource) {
  RGBDP_REQUIRE_SHARED("kinect-negatives");
  PcdSource source(test::sharedData("kinect-negatives"), {});
  ASSERT_EQ(source.frameCount(), std::optional<std::size_t>(3));
  EXPECT_TRUE(source.seekable());
  EXPECT_EQ(source.files()[0], test::sharedData("kinect-negatives/frame_20121214T142255.814212.pcd"));
  Frame f;
  std::vector<double> stamps;
  while (source.next(f)) {
    EXPECT_EQ(f.index, static_cast<std::int64_t>(stamps.size()));
    EXPECT_EQ(f.validDepthCount(), kRealFrames[stamps.size()].valid);
    stamps.push_back(f.stamp);
  }
  ASSERT_EQ(stamps.size(), 3u);
  EXPECT_NEAR(stamps[1] - stamps[0], 0.254471, 1e-6);
  EXPECT_NEAR(stamps[2] - stamps[1], 0.263712, 1e-6);
  EXPECT_FALSE(source.next(f));
  source.seek(1);
  ASSERT_TRUE(source.next(f));
  EXPECT_EQ(f.index, 1);
  EXPECT_EQ(f.validDepthCount(), kRealFrames[1].valid);
  EXPECT_THROW(source.seek(3), Error);
}

TEST(Pcd, SingleFileSourceAndBadFileInFolder) {
  const std::string dir = test::tempDir();
  writePcd(dir + "/a.pcd", makeFrame(), PcdEncoding::Binary);
  writeBytes(dir, "b.pcd", "VERSION 0.7\nnonsense\n");
  writePcd(dir + "/c.PCD", makeFrame(4, 3), PcdEncoding::Ascii);
  PcdSource single(dir + "/a.pcd", {});
  EXPECT_EQ(single.frameCount(), std::optional<std::size_t>(1));
  PcdSource folder(dir, {});
  ASSERT_EQ(folder.frameCount(), std::optional<std::size_t>(3));
  Frame f;
  ASSERT_TRUE(folder.next(f));
  EXPECT_EQ(f.points.cols, 8);
  EXPECT_THROW(folder.next(f), Error);  // b.pcd
  ASSERT_TRUE(folder.next(f));          // the source goes on after a bad file
  EXPECT_EQ(f.points.cols, 4);
  EXPECT_EQ(f.index, 2);
  EXPECT_FALSE(folder.next(f));
}

TEST(PcdViewpoint, CloudViewpointRoundTrips) {
  PcdCloud c = frameToPcd(makeFrame());
  Pose pose = Pose::Identity();
  pose.translate(Eigen::Vector3d(0.5, -1.25, 2.0));
  pose.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  c.viewpoint = pose;
  for (PcdEncoding e : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    const PcdCloud back = parsePcd(encodePcd(c, e), "viewpoint.pcd");
    EXPECT_TRUE(back.viewpoint.isApprox(pose, 1e-6)) << pcdEncodingName(e);
    EXPECT_FALSE(pcdToFrame(back).sensor_pose.has_value());
  }
}
