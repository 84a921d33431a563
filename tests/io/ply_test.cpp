// Tests of the PLY reader/writer (io/ply.h) and of the PCD label field and header comments (io/pcd.h).
#include "rgbd_people/io/ply.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "support/test_support.h"

using namespace rgbd_people;

namespace {

// Awkward floats, NaN included, colours and labels.
PointCloudXYZRGB makeCloud(std::size_t n) {
  PointCloudXYZRGB c;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> coord(-3.f, 3.f);
  for (std::size_t i = 0; i < n; ++i) {
    c.xyz.emplace_back(coord(rng), coord(rng) * 1e-3f, coord(rng) * 1e4f);
    c.bgr.emplace_back(std::uint8_t(i * 37), std::uint8_t(255 - i), std::uint8_t(i * 3 + 1));
    c.label.push_back(std::uint32_t(i % 21 + (i == 5 ? 4000000000u : 0u)));
  }
  c.xyz[2].y() = std::numeric_limits<float>::quiet_NaN();
  return c;
}

void expectSame(const PointCloudXYZRGB& a, const PointCloudXYZRGB& b) {
  ASSERT_EQ(a.xyz.size(), b.xyz.size());
  for (std::size_t i = 0; i < a.xyz.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(a.xyz[i][k])) EXPECT_TRUE(std::isnan(b.xyz[i][k])) << i;
      else EXPECT_EQ(a.xyz[i][k], b.xyz[i][k]) << i << " " << k;
    }
  }
  EXPECT_EQ(a.bgr, b.bgr);
  EXPECT_EQ(a.label, b.label);
}

TEST(Ply, RoundTripInEveryEncoding) {
  PlyCloud c;
  c.source = "generated";
  c.cloud = makeCloud(40);
  c.comments = {"first comment", "rgbd_people body_model joints nite15 links 16"};
  for (PlyEncoding e : {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian}) {
    const PlyCloud back = parsePly(encodePly(c, e), "buffer");
    EXPECT_EQ(back.encoding, e);
    EXPECT_EQ(back.comments, c.comments);
    expectSame(c.cloud, back.cloud);
  }
  PlyCloud bare;
  bare.cloud.xyz = {{1, 2, 3}};
  const PlyCloud back = parsePly(encodePly(bare, PlyEncoding::Ascii), "buffer");
  EXPECT_TRUE(back.cloud.bgr.empty());
  EXPECT_TRUE(back.cloud.label.empty());
  const std::string path = test::tempDir() + "/cloud.ply";
  writePly(path, c);
  expectSame(c.cloud, readPlyFile(path).cloud);
}

TEST(Ply, ReadsOtherLayoutsAndSkipsOtherElements) {
  // Double coordinates, extra properties, a face element before and after the vertices.
  const std::string text =
      "ply\r\nformat ascii 1.0\nobj_info made by hand\ncomment hello\nelement camera 1\nproperty list uchar int ids\n"
      "element vertex 2\nproperty double x\nproperty double y\nproperty double z\nproperty float nx\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty short label\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "3 7 8 9\n0.5 -1.25 2 0 10 20 30 4\n1 2 3 0.5 255 0 1 20\n3 0 1 1\n";
  const PlyCloud c = parsePly(text, "hand.ply");
  ASSERT_EQ(c.cloud.xyz.size(), 2u);
  EXPECT_EQ(c.cloud.xyz[0], Eigen::Vector3f(0.5f, -1.25f, 2.f));
  EXPECT_EQ(c.cloud.bgr[0], cv::Vec3b(30, 20, 10));
  EXPECT_EQ(c.cloud.label[1], 20u);
  EXPECT_EQ(c.comments, std::vector<std::string>{"hello"});
}

TEST(Ply, BadFilesGiveOneLineErrors) {
  PlyCloud c;
  c.cloud = makeCloud(10);
  const std::string good = encodePly(c, PlyEncoding::BinaryLittleEndian);
  const std::string header = good.substr(0, good.find("end_header\n") + 11);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "not a PLY file"},
      {"pcd\n", "not a PLY file"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "no end_header"},
      {"ply\nformat ascii 2.0\nend_header\n", "unsupported version"},
      {"ply\nelement vertex 1\nproperty float x\nend_header\n1\n", "no format line"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "unknown type 'quad'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n", "no x, y and z"},
      {"ply\nformat ascii 1.0\nelement face 0\nend_header\n", "no vertex element"},
      {"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5\n",
       "truncated: the ascii data end in vertex 1"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 two 3\n",
       "vertex 0: 'two' is not a finite number"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
       "property uchar green\nproperty uchar blue\nend_header\n1 2 3 300 0 0\n",
       "vertex 0: '300' is not an integer"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float label\n"
       "end_header\n1 2 3 4\n",
       "'label' must be an integer type"},
      {header + good.substr(header.size(), 50), "truncated: the binary data end in vertex 2"},
  };
  for (const auto& [bytes, needle] : cases) {
    try {
      parsePly(bytes, "bad.ply");
      ADD_FAILURE() << "no error for: " << needle;
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("bad.ply"), std::string::npos) << m;
      EXPECT_NE(m.find(needle), std::string::npos) << "expected '" << needle << "' in: " << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
  EXPECT_THROW(readPlyFile(test::tempDir() + "/no_such.ply"), Error);
  PlyCloud odd = c;
  odd.cloud.label.pop_back();
  EXPECT_THROW(encodePly(odd, PlyEncoding::Ascii), Error);
}

TEST(Ply, CarriageReturnInACommentIsKeptAsASpace) {
  // The fuzzer's find: a '\r' inside a comment line was kept, so encodePly refused the comment it had
  // read ('a comment holds a line break'). Now it becomes a space (one at either end is trimmed).
  const std::string path = std::string(RGBDP_SOURCE_DIR) + "/fuzz/regressions/ply/comment_with_carriage_return.ply";
  const PlyCloud c = readPlyFile(path);
  EXPECT_EQ(c.comments, std::vector<std::string>{"rgbd_people body_model"});
  for (PlyEncoding e : {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian})
    EXPECT_EQ(parsePly(encodePly(c, e), "again.ply").comments, c.comments);
}

TEST(Ply, HugeCountsOverLittleDataAreReadCorrectly) {
  // A vertex count of 2^28 over 38 bytes of data used to allocate 5 GB (xyz, colour, label) before
  // reading them (libFuzzer: out-of-memory), and 2^28 items of an element without properties took
  // seconds to step through (libFuzzer: timeout). The answers are checked here; that they come at
  // once is checked by the fuzz.ply test, which replays these inputs under libFuzzer's time and
  // memory limits.
  const std::string dir = std::string(RGBDP_SOURCE_DIR) + "/fuzz/regressions/ply/";
  try {
    readPlyFile(dir + "huge_vertex_count_tiny_data.ply");
    ADD_FAILURE() << "no error for 2^28 vertices in 38 bytes";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("huge_vertex_count_tiny_data.ply: truncated: the binary data end in vertex 2 (38 bytes)"),
              std::string::npos)
        << e.what();
  }
  const PlyCloud c = readPlyFile(dir + "empty_element_huge_count.ply");
  ASSERT_EQ(c.cloud.xyz.size(), 1u);
  EXPECT_EQ(c.cloud.xyz[0], Eigen::Vector3f(0.5f, -1.f, 2.f));
}

TEST(PcdLabels, LabelAndCommentsRoundTripInEveryEncoding) {
  PcdCloud c;
  c.source = "generated";
  c.cloud = makeCloud(30);
  c.width = 30;
  c.height = 1;
  c.comments = {"rgbd_people body_model joints kinect20 links 21"};
  for (PcdEncoding e : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    const PcdCloud back = parsePcd(encodePcd(c, e), "buffer");
    EXPECT_TRUE(back.hasLabel());
    EXPECT_EQ(back.comments, c.comments);
    expectSame(c.cloud, back.cloud);
  }
  // Without labels and comments nothing of them appears.
  c.cloud.label.clear();
  c.comments.clear();
  const PcdCloud back = parsePcd(encodePcd(c, PcdEncoding::Binary), "buffer");
  EXPECT_FALSE(back.hasLabel());
  EXPECT_TRUE(back.comments.empty());
}

TEST(PcdLabels, ReadsIntegerLabelsAndRejectsOthers) {
  const std::string head = "# hand made\nVERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 2\nTYPE F F F ";
  const std::string tail = "\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 7\n4 5 6 ";
  const PcdCloud ok = parsePcd(head + "U" + tail + "65535\n", "ok.pcd");
  EXPECT_EQ(ok.cloud.label, (std::vector<std::uint32_t>{7, 65535}));
  EXPECT_EQ(ok.comments, std::vector<std::string>{"hand made"});
  // A carriage return inside a comment line (the fuzzer's find) is kept as a space, so that the comment
  // can be written again; a CRLF line ending is not part of the comment.
  const PcdCloud cr = parsePcd("#\rhand\rmade \r\n" + head.substr(12) + "U" + tail + "1\n", "cr.pcd");
  EXPECT_EQ(cr.comments, std::vector<std::string>{"hand made"});
  EXPECT_EQ(parsePcd(encodePcd(cr, PcdEncoding::Ascii), "again.pcd").comments, cr.comments);
  for (const auto& [bytes, needle] : std::vector<std::pair<std::string, std::string>>{
           {"VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F F" + tail + "1\n", "field 'label' must be an integer"},
           {head + "I" + tail + "-3\n", "label -3 is outside"}}) {
    try {
      parsePcd(bytes, "bad.pcd");
      ADD_FAILURE() << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "expected '" << needle << "' in: " << e.what();
    }
  }
}

}  // namespace
