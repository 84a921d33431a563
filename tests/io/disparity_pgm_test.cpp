// Tests of the raw Kinect v1 disparity PGM reader (Freiburg RGB-D People).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/disparity_pgm.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

const char* kFreiburg = "freiburg-rgbd-people/seq0_0000_0.pgm";

template <class F>
void expectError(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown; expected one containing '" << part << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message: " << e.what();
  }
}

/// A P5 PGM with the given header text and 16-bit samples in the given byte order.
std::string pgm(const std::string& header, const std::vector<int>& samples, bool two_bytes = true, bool little = true) {
  std::string out = header;
  for (int v : samples) {
    if (!two_bytes) {
      out += static_cast<char>(v);
    } else if (little) {
      out += static_cast<char>(v & 0xff);
      out += static_cast<char>(v >> 8);
    } else {
      out += static_cast<char>(v >> 8);
      out += static_cast<char>(v & 0xff);
    }
  }
  return out;
}

PgmImage parse(const std::string& s, PgmByteOrder order = PgmByteOrder::LittleEndian) {
  return parsePgm(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), "t.pgm", order);
}

Frame decode(const std::string& s, const SourceOptions& options = {}) {
  return decodeDisparityPgm(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), "t.pgm", options);
}

std::vector<float> validValues(const cv::Mat& depth) {
  std::vector<float> v;
  for (int r = 0; r < depth.rows; ++r)
    for (int c = 0; c < depth.cols; ++c)
      if (std::isfinite(depth.at<float>(r, c))) v.push_back(depth.at<float>(r, c));
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST(DisparityPgm, FreiburgFrame) {
  RGBDP_REQUIRE_SHARED(kFreiburg);
  DisparityPgmSource source(test::sharedData(kFreiburg));
  ASSERT_EQ(source.frameCount(), std::optional<std::size_t>(1));
  Frame f;
  ASSERT_TRUE(source.next(f));
  EXPECT_FALSE(source.next(f));
  EXPECT_EQ(f.depth.cols, 640);
  EXPECT_EQ(f.depth.rows, 480);
  EXPECT_TRUE(f.color.empty());
  EXPECT_EQ(f.depth_intrinsics, Intrinsics::kinectV1());
  EXPECT_DOUBLE_EQ(f.stamp, 0.0);
  EXPECT_EQ(f.validDepthCount(), 278792u);
  const std::vector<float> z = validValues(f.depth);
  ASSERT_EQ(z.size(), 278792u);
  // z = 1 / (a * raw + b): raw 780 (the smallest) -> 1.06896 m; raw 1053 -> 10.3008 m.
  EXPECT_FLOAT_EQ(z.front(), static_cast<float>(1.0 / (-0.0030711016 * 780 + 3.3309495161)));
  EXPECT_FLOAT_EQ(z.back(), static_cast<float>(1.0 / (-0.0030711016 * 1053 + 3.3309495161)));
  EXPECT_NEAR(z.front(), 1.0690, 1e-4);
  EXPECT_NEAR(z.back(), 10.3008, 1e-4);
  EXPECT_NEAR(z[z.size() / 2], 2.6131, 1e-4);
}

TEST(DisparityPgm, FreiburgRotate90PutsTheFloorAtTheBottom) {
  RGBDP_REQUIRE_SHARED(kFreiburg);
  const std::string bytes = readFile(test::sharedData(kFreiburg));
  const Frame raw = decode(bytes);
  SourceOptions options;
  options.rotate90 = true;
  const Frame f = decode(bytes, options);
  ASSERT_EQ(f.depth.cols, 480);
  ASSERT_EQ(f.depth.rows, 640);
  EXPECT_EQ(f.depth_intrinsics, (Intrinsics{525, 525, 239.5, 319.5, 480, 640}));
  EXPECT_EQ(f.validDepthCount(), raw.validDepthCount());
  // Clockwise: rotated(v', u') = raw(479 - u', v').
  for (int v = 0; v < 640; v += 37)
    for (int u = 0; u < 480; u += 29) {
      const float a = f.depth.at<float>(v, u), b = raw.depth.at<float>(479 - u, v);
      ASSERT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << v << "," << u;
    }
  // The bottom 40 rows see the floor: all valid points lie 1.1 .. 1.6 m below the optical centre
  // (y down), i.e. the sensor stood upright and about 1.3 m above the floor after the rotation.
  std::vector<double> y;
  for (int v = 600; v < 640; ++v)
    for (int u = 0; u < 480; ++u) {
      const Eigen::Vector3f p = f.pointAt(u, v);
      if (std::isfinite(p.z())) y.push_back(p.y());
    }
  ASSERT_GT(y.size(), 10000u);
  std::sort(y.begin(), y.end());
  EXPECT_GT(y[y.size() / 20], 1.1);
  EXPECT_LT(y[y.size() * 19 / 20], 1.6);
}

TEST(DisparityPgm, HeaderWithCommentsAndConversion) {
  const std::string s = pgm("P5\n# a comment\n4 # width\n3\n# maxval next\n65535\n",
                            {780, 2047, 1200, 900, 0, 1084, 1000, 900, 900, 900, 900, 900});
  const PgmImage image = parse(s);
  EXPECT_EQ(image.width, 4);
  EXPECT_EQ(image.height, 3);
  EXPECT_EQ(image.maxval, 65535);
  EXPECT_EQ(image.samples.at<std::uint16_t>(0, 0), 780);
  EXPECT_EQ(image.samples.at<std::uint16_t>(1, 2), 1000);
  EXPECT_EQ(image.samples.at<std::uint16_t>(2, 3), 900);
  const Frame f = decode(s);
  EXPECT_FLOAT_EQ(f.depth.at<float>(0, 0), static_cast<float>(1.0 / (-0.0030711016 * 780 + 3.3309495161)));
  EXPECT_TRUE(std::isnan(f.depth.at<float>(0, 1)));  // 2047 = invalid
  EXPECT_TRUE(std::isnan(f.depth.at<float>(0, 2)));  // 1200 -> z < 0
  EXPECT_FLOAT_EQ(f.depth.at<float>(1, 0), static_cast<float>(1.0 / 3.3309495161));  // raw 0 -> 0.30 m
  EXPECT_FLOAT_EQ(f.depth.at<float>(1, 1), static_cast<float>(1.0 / (-0.0030711016 * 1084 + 3.3309495161)));
  EXPECT_EQ(f.depth_intrinsics, Intrinsics::kinectV1().resized(4, 3));
}

TEST(DisparityPgm, ByteOrderAndEightBit) {
  const std::string big = pgm("P5 2 1 2047\n", {0x0102, 0x07ff}, true, false);
  const PgmImage be = parse(big, PgmByteOrder::BigEndian);
  EXPECT_EQ(be.samples.at<std::uint16_t>(0, 0), 0x0102);
  EXPECT_EQ(be.samples.at<std::uint16_t>(0, 1), 0x07ff);
  // Read little-endian, 0x07ff becomes 0xff07 > maxval: refused, not silently wrong.
  expectError([&] { parse(big); }, "exceeds maxval 2047 (wrong byte order?)");

  const PgmImage eight = parse(pgm("P5 2 2 255\n", {0, 17, 200, 255}, false));
  EXPECT_EQ(eight.samples.type(), CV_16UC1);
  EXPECT_EQ(eight.samples.at<std::uint16_t>(1, 0), 200);
  expectError([&] { parse(pgm("P5 1 1 100\n", {101}, false)); }, "exceeds maxval 100");
}

TEST(DisparityPgm, TruncatedAndTrailingData) {
  std::string s = pgm("P5 4 4 65535\n", std::vector<int>(16, 900));
  expectError([&] { parse(s.substr(0, s.size() - 1)); }, "t.pgm: truncated: header says 4x4 with 2 byte(s) per sample (32 bytes) but the file holds 31 bytes");
  expectError([&] { parse(s + "xx"); }, "2 unexpected bytes after the image data");
  expectError([&] { parse("P5 4 4 65535\n"); }, "truncated");
  expectError([&] { parse("P5 4 4 65535"); }, "not followed by any image data");
}

TEST(DisparityPgm, BadHeaders) {
  expectError([] { parse(""); }, "t.pgm: not a binary PGM");
  expectError([] { parse("P6 1 1 255\n\x01\x02\x03"); }, "not a binary PGM");
  expectError([] { parse("P2 1 1 255\n1"); }, "ASCII (P2) PGM is not supported");
  expectError([] { parse("P51 1 255\n\x01"); }, "no whitespace after \"P5\"");
  expectError([] { parse("P5 -1 1 255\n\x01"); }, "the width is not a positive decimal number");
  expectError([] { parse("P5 0 1 255\n"); }, "image size 0x1 is out of range");
  expectError([] { parse("P5 100000 100000 255\n"); }, "out of range");
  expectError([] { parse("P5 1 1 0\n\x01"); }, "maxval 0 is out of range");
  expectError([] { parse("P5 1 1 65536\n\x01\x01"); }, "maxval 65536 is out of range");
  expectError([] { parse("P5 1 1"); }, "header ends before the maxval");
  expectError([] { parse("P5 1x 1 255\n\x01"); }, "unexpected character after the width");
  expectError([] { parse("P5 99999999999 1 255\n"); }, "the width is too large");
}

TEST(DisparityPgm, FolderIsASortedSequence) {
  const fs::path dir = test::tempDir();
  for (int i : {10, 2, 1}) {
    std::ofstream(dir / ("seq_" + std::to_string(i) + ".pgm"), std::ios::binary) << pgm("P5 4 3 65535\n", {800 + i, 900, 900, 900, 900, 900, 900, 900, 900, 900, 900, 901});
  }
  std::ofstream(dir / "notes.txt") << "not a pgm";
  SourceOptions options;
  options.rotate90 = true;
  DisparityPgmSource source(dir.string(), options);
  ASSERT_EQ(source.frameCount(), std::optional<std::size_t>(3));
  const int order[3] = {1, 2, 10};
  Frame f;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(source.next(f));
    EXPECT_EQ(f.index, i);
    EXPECT_DOUBLE_EQ(f.stamp, i / 30.0);
    ASSERT_EQ(f.depth.size(), cv::Size(3, 4));  // 4x3 rotated
    // Rotated clockwise: the raw top-left pixel ends top-right, the raw bottom-right bottom-left.
    EXPECT_FLOAT_EQ(f.depth.at<float>(3, 0), static_cast<float>(1.0 / (-0.0030711016 * 901 + 3.3309495161)));
    EXPECT_FLOAT_EQ(f.depth.at<float>(0, 2), static_cast<float>(1.0 / (-0.0030711016 * (800 + order[i]) + 3.3309495161)));
  }
  EXPECT_FALSE(source.next(f));
  source.seek(2);
  ASSERT_TRUE(source.next(f));
  EXPECT_EQ(f.index, 2);
  expectError([&] { source.seek(5); }, "cannot seek");
}

TEST(DisparityPgm, MissingAndEmpty) {
  const std::string dir = test::tempDir();
  expectError([&] { DisparityPgmSource s(dir + "/none.pgm"); }, "none.pgm: no such file or folder");
  expectError([&] { DisparityPgmSource s(dir); }, "no .pgm files");
  std::ofstream(dir + "/bad.pgm") << "P5 2 2 65535\n\x01";
  DisparityPgmSource s(dir);
  Frame f;
  expectError([&] { s.next(f); }, "bad.pgm: truncated");
}

TEST(DisparityPgm, RotatedIntrinsicsProjectConsistently) {
  const Intrinsics k{520, 530, 310.0, 250.0, 640, 480};
  const Intrinsics r = rotateIntrinsicsClockwise(k);
  EXPECT_EQ(r, (Intrinsics{530, 520, 229.0, 310.0, 480, 640}));
  // A point seen at raw pixel (u, v) appears at rotated pixel (479 - v, u).
  const Eigen::Vector3d p(0.3, -0.2, 2.0);
  const Eigen::Vector2d raw = k.project(p);
  const Eigen::Vector2d rot = r.project(Eigen::Vector3d(-p.y(), p.x(), p.z()));
  EXPECT_NEAR(rot.x(), 479 - raw.y(), 1e-9);
  EXPECT_NEAR(rot.y(), raw.x(), 1e-9);
}

TEST(DisparityPgm, NonFiniteCoefficientsAreRefused) {
  SourceOptions options;
  options.io.disparity_a = std::nan("");
  expectError([&] { decode(pgm("P5 1 1 65535\n", {900}), options); }, "io.disparity_a");
}
