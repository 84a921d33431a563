// Tests of the depth + colour image pair reader and the intrinsics YAML reader/writer.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/image_pairs.h"
#include "rgbd_people/io/intrinsics_yaml.h"
#include "rgbd_people/io/pcd.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

const char* kNegatives = "kinect-negatives/tiff";

/// Known 16-bit depth: a gradient with some zeros (missing).
cv::Mat syntheticDepth(int w, int h, int seed = 0) {
  cv::Mat d(h, w, CV_16UC1);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) d.at<std::uint16_t>(r, c) = ((r + c + seed) % 7 == 0) ? 0 : static_cast<std::uint16_t>(500 + 13 * r + 7 * c + seed);
  return d;
}

cv::Mat syntheticColor(int w, int h, int seed = 0) {
  cv::Mat c(h, w, CV_8UC3);
  for (int r = 0; r < h; ++r)
    for (int k = 0; k < w; ++k) c.at<cv::Vec3b>(r, k) = cv::Vec3b(static_cast<uchar>(r * 3 + seed), static_cast<uchar>(k * 5), static_cast<uchar>((r + k) % 256));
  return c;
}

void write(const fs::path& p, const cv::Mat& m) {
  fs::create_directories(p.parent_path());
  ASSERT_TRUE(cv::imwrite(p.string(), m)) << p;
}

void writeText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

/// Expects `f` to throw Error whose message contains `part`.
template <class F>
void expectPairError(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown; expected one containing '" << part << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message: " << e.what();
  }
}

/// Depth and colour of `f` equal the 16-bit image `d` (mm) and colour `c` exactly.
void expectSame(const Frame& f, const cv::Mat& d, const cv::Mat& c) {
  ASSERT_EQ(f.depth.type(), CV_32FC1);
  ASSERT_EQ(f.depth.size(), d.size());
  for (int r = 0; r < d.rows; ++r)
    for (int k = 0; k < d.cols; ++k) {
      const std::uint16_t v = d.at<std::uint16_t>(r, k);
      const float z = f.depth.at<float>(r, k);
      if (v == 0)
        ASSERT_TRUE(std::isnan(z)) << r << "," << k;
      else
        ASSERT_EQ(z, static_cast<float>(v * 0.001)) << r << "," << k;
    }
  if (c.empty()) {
    EXPECT_TRUE(f.color.empty());
  } else {
    ASSERT_EQ(f.color.type(), CV_8UC3);
    EXPECT_EQ(cv::norm(f.color, c, cv::NORM_INF), 0.0);
  }
}

}  // namespace

// ---- real data: PCL grabber TIFF pairs -----------------------------------------------------------

TEST(ImagePairs, KinectNegativesTiffPairs) {
  RGBDP_REQUIRE_SHARED(kNegatives);
  ImagePairSource source(test::sharedData(kNegatives));
  ASSERT_EQ(source.frameCount(), std::optional<std::size_t>(3));
  EXPECT_FALSE(source.depthOnly());
  EXPECT_EQ(fs::path(source.pairs()[0].depth).filename(), "frame_20121214T142255.814212_depth.tiff");
  EXPECT_EQ(fs::path(source.pairs()[0].color).filename(), "frame_20121214T142255.814212_rgb.tiff");

  const double stamps[3] = {1355494975.814212, 1355494976.068683, 1355494976.332395};
  const std::size_t valid[3] = {271575, 271395, 271328};
  const float zmin[3] = {0.671f, 0.671f, 0.666f};
  const float zmax[3] = {1.713f, 1.731f, 1.713f};
  Frame f;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(source.next(f));
    EXPECT_EQ(f.index, i);
    EXPECT_NEAR(f.stamp, stamps[i], 1e-6);
    EXPECT_EQ(f.depth.cols, 640);
    EXPECT_EQ(f.depth.rows, 480);
    EXPECT_EQ(f.color.type(), CV_8UC3);
    EXPECT_EQ(f.color.size(), f.depth.size());
    EXPECT_EQ(f.depth_intrinsics, Intrinsics::kinectV1());
    EXPECT_EQ(f.color_intrinsics, Intrinsics::kinectV1());
    EXPECT_EQ(f.validDepthCount(), valid[i]);
    double lo, hi;
    cv::Mat mask = f.depth == f.depth;  // not NaN
    cv::minMaxLoc(f.depth, &lo, &hi, nullptr, nullptr, mask);
    EXPECT_FLOAT_EQ(static_cast<float>(lo), zmin[i]);
    EXPECT_FLOAT_EQ(static_cast<float>(hi), zmax[i]);
  }
  EXPECT_FALSE(source.next(f));
  source.seek(1);
  ASSERT_TRUE(source.next(f));
  EXPECT_EQ(f.index, 1);
  EXPECT_EQ(f.validDepthCount(), valid[1]);
  expectPairError([&] { source.seek(4); }, "cannot seek");
}

TEST(ImagePairs, KinectNegativesTiffDepthMatchesThePcd) {
  RGBDP_REQUIRE_SHARED(kNegatives);
  RGBDP_REQUIRE_SHARED("kinect-negatives/frame_20121214T142255.814212.pcd");
  ImagePairSource source(test::sharedData(kNegatives));
  Frame tiff;
  ASSERT_TRUE(source.next(tiff));
  const Frame pcd = pcdToFrame(readPcdFile(test::sharedData("kinect-negatives/frame_20121214T142255.814212.pcd")));
  ASSERT_EQ(pcd.depth.size(), tiff.depth.size());
  std::size_t both = 0, only_tiff = 0, only_pcd = 0;
  double worst = 0.0;
  for (int r = 0; r < 480; ++r)
    for (int c = 0; c < 640; ++c) {
      const float a = tiff.depth.at<float>(r, c), b = pcd.depth.at<float>(r, c);
      if (std::isfinite(a) && std::isfinite(b)) {
        ++both;
        worst = std::max(worst, static_cast<double>(std::abs(a - b)));
      } else if (std::isfinite(a)) {
        ++only_tiff;
      } else if (std::isfinite(b)) {
        ++only_pcd;
      }
    }
  EXPECT_EQ(both, 271575u);  // the TIFF's valid count: the same pixels are valid in both files
  EXPECT_EQ(only_tiff, 0u);
  EXPECT_EQ(only_pcd, 0u);
  EXPECT_LT(worst, 1e-6);  // float rounding of mm * 0.001 only
}

// ---- synthetic layouts ---------------------------------------------------------------------------

TEST(ImagePairs, SubfolderLayoutRoundTripsExactly) {
  const fs::path dir = test::tempDir();
  for (int i = 0; i < 3; ++i) {
    write(dir / "depth" / (std::to_string(i) + ".png"), syntheticDepth(40, 30, i));
    write(dir / "rgb" / (std::to_string(i) + ".png"), syntheticColor(40, 30, i));
  }
  ImagePairSource source(dir.string());
  ASSERT_EQ(source.frameCount(), std::optional<std::size_t>(3));
  Frame f;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(source.next(f));
    expectSame(f, syntheticDepth(40, 30, i), syntheticColor(40, 30, i));
    EXPECT_DOUBLE_EQ(f.stamp, i / 30.0);  // no stamps in "0.png": index * default period
    EXPECT_EQ(f.depth_intrinsics, Intrinsics::kinectV1().resized(40, 30));
  }
}

TEST(ImagePairs, NaturalOrderAndColorFolderNames) {
  const fs::path root = test::tempDir();
  for (const char* color_dir : {"color", "colour"}) {
    const fs::path dir = root / color_dir;
    for (int i : {10, 2, 1}) {
      write(dir / "depth" / (std::to_string(i) + ".png"), syntheticDepth(8, 6, i));
      write(dir / color_dir / (std::to_string(i) + ".jpg"), syntheticColor(8, 6, i));
    }
    ImagePairSource source(dir.string());
    ASSERT_EQ(source.pairs().size(), 3u);
    EXPECT_EQ(fs::path(source.pairs()[0].depth).filename(), "1.png");
    EXPECT_EQ(fs::path(source.pairs()[1].depth).filename(), "2.png");
    EXPECT_EQ(fs::path(source.pairs()[2].depth).filename(), "10.png");
    EXPECT_EQ(fs::path(source.pairs()[2].color).filename(), "10.jpg");
  }
}

TEST(ImagePairs, SuffixLayoutWithStampsInNames) {
  const fs::path dir = test::tempDir();
  write(dir / "1305031102.275304_depth.png", syntheticDepth(16, 12, 1));
  write(dir / "1305031102.275304_color.png", syntheticColor(16, 12, 1));
  write(dir / "1305031102.175304_depth.png", syntheticDepth(16, 12, 0));
  write(dir / "1305031102.175304_color.png", syntheticColor(16, 12, 0));
  writeText(dir / "notes.txt", "ignored");
  ImagePairSource source(dir.string());
  ASSERT_EQ(source.pairs().size(), 2u);
  Frame f;
  ASSERT_TRUE(source.next(f));
  EXPECT_DOUBLE_EQ(f.stamp, 1305031102.175304);
  expectSame(f, syntheticDepth(16, 12, 0), syntheticColor(16, 12, 0));
  ASSERT_TRUE(source.next(f));
  EXPECT_DOUBLE_EQ(f.stamp, 1305031102.275304);
}

TEST(ImagePairs, DepthOnlyFolder) {
  const fs::path root = test::tempDir();
  const fs::path dir = root / "flat";
  write(dir / "a_depth.png", syntheticDepth(8, 6, 0));
  write(dir / "b_depth.tiff", syntheticDepth(8, 6, 1));
  ImagePairSource source(dir.string());
  EXPECT_TRUE(source.depthOnly());
  Frame f;
  ASSERT_TRUE(source.next(f));
  expectSame(f, syntheticDepth(8, 6, 0), cv::Mat());
  ASSERT_TRUE(source.next(f));
  expectSame(f, syntheticDepth(8, 6, 1), cv::Mat());

  const fs::path sub = root / "sub";
  write(sub / "depth" / "0.png", syntheticDepth(8, 6, 0));
  EXPECT_TRUE(ImagePairSource(sub.string()).depthOnly());
}

TEST(ImagePairs, GreyAndBgraColourBecomeBgr) {
  const cv::Mat depth = syntheticDepth(8, 6);
  std::vector<uchar> d, grey_png, bgra_png;
  cv::imencode(".png", depth, d);
  cv::Mat grey(6, 8, CV_8UC1, cv::Scalar(77)), bgra(6, 8, CV_8UC4, cv::Scalar(1, 2, 3, 200));
  cv::imencode(".png", grey, grey_png);
  cv::imencode(".png", bgra, bgra_png);
  const std::string ds(d.begin(), d.end());
  Frame f = decodeImagePair(ds, std::string(grey_png.begin(), grey_png.end()), "mem");
  ASSERT_EQ(f.color.type(), CV_8UC3);
  EXPECT_EQ(f.color.at<cv::Vec3b>(2, 3), cv::Vec3b(77, 77, 77));
  f = decodeImagePair(ds, std::string(bgra_png.begin(), bgra_png.end()), "mem");
  ASSERT_EQ(f.color.type(), CV_8UC3);
  EXPECT_EQ(f.color.at<cv::Vec3b>(5, 7), cv::Vec3b(1, 2, 3));
}

TEST(ImagePairs, LowResolutionDepthWithVgaColour) {
  const fs::path root = test::tempDir();
  const fs::path dir = root / "good";
  write(dir / "x_depth.png", syntheticDepth(160, 120));
  write(dir / "x_rgb.png", syntheticColor(640, 480));
  ImagePairSource source(dir.string());
  Frame f;
  ASSERT_TRUE(source.next(f));
  EXPECT_EQ(f.color_intrinsics, Intrinsics::kinectV1());
  EXPECT_EQ(f.depth_intrinsics.width, 160);
  EXPECT_DOUBLE_EQ(f.depth_intrinsics.fx, 525.0 / 4);
  EXPECT_DOUBLE_EQ(f.depth_intrinsics.cx, (319.5 + 0.5) / 4 - 0.5);

  const fs::path bad = root / "bad";
  write(bad / "x_depth.png", syntheticDepth(160, 120));
  write(bad / "x_rgb.png", syntheticColor(640, 360));
  ImagePairSource bad_source(bad.string());
  expectPairError([&] { bad_source.next(f); }, "aspect");
}

TEST(ImagePairs, FloatTiffInMetres) {
  const fs::path root = test::tempDir();
  const fs::path dir = root / "m";
  cv::Mat m(3, 4, CV_32FC1, cv::Scalar(1.25f));
  m.at<float>(0, 0) = 0.0f;
  m.at<float>(1, 1) = std::numeric_limits<float>::quiet_NaN();
  m.at<float>(2, 2) = -1.0f;
  write(dir / "a_depth.tiff", m);
  Frame f;
  ImagePairSource source(dir.string());
  ASSERT_TRUE(source.next(f));
  EXPECT_EQ(f.validDepthCount(), 9u);
  EXPECT_EQ(f.depth.at<float>(2, 3), 1.25f);
  EXPECT_TRUE(std::isnan(f.depth.at<float>(0, 0)));

  const fs::path mm = root / "mm";
  write(mm / "a_depth.tiff", cv::Mat(3, 4, CV_32FC1, cv::Scalar(1250.0f)));
  ImagePairSource mm_source(mm.string());
  expectPairError([&] { mm_source.next(f); }, "expected metres");
}

TEST(ImagePairs, IntrinsicsPrecedence) {
  const fs::path dir = test::tempDir();
  write(dir / "depth/0.png", syntheticDepth(320, 240));
  write(dir / "rgb/0.png", syntheticColor(640, 480));
  Intrinsics cam{600, 610, 320, 240, 640, 480};
  writeIntrinsicsYaml((dir / "camera.yaml").string(), cam);
  Frame f;
  {
    ImagePairSource s(dir.string());
    ASSERT_TRUE(s.next(f));
    EXPECT_EQ(f.color_intrinsics, cam);
    EXPECT_EQ(f.depth_intrinsics, cam.resized(320, 240));
  }
  Intrinsics in_folder{500, 500, 300, 200, 640, 480};
  writeIntrinsicsYaml((dir / "intrinsics.yaml").string(), in_folder);
  {
    ImagePairSource s(dir.string());
    ASSERT_TRUE(s.next(f));
    EXPECT_EQ(f.color_intrinsics, in_folder);  // intrinsics.yaml before camera.yaml
  }
  SourceOptions options;
  Intrinsics file_k{400, 400, 150, 100, 320, 240};
  options.intrinsics_file = (dir / "elsewhere" / "k.yaml").string();
  writeIntrinsicsYaml(options.intrinsics_file, file_k);
  {
    ImagePairSource s(dir.string(), options);
    ASSERT_TRUE(s.next(f));
    EXPECT_EQ(f.depth_intrinsics, file_k);
    EXPECT_EQ(f.color_intrinsics, file_k.resized(640, 480));
  }
  options.intrinsics = Intrinsics{700, 700, 319.5, 239.5, 640, 480};
  {
    ImagePairSource s(dir.string(), options);
    ASSERT_TRUE(s.next(f));
    EXPECT_EQ(f.color_intrinsics, *options.intrinsics);
  }
  options.intrinsics = Intrinsics{700, 700, 319.5, 239.5, 640, 400};
  expectPairError([&] { ImagePairSource s(dir.string(), options); s.next(f); }, "aspect ratio");
}

// ---- associations file ---------------------------------------------------------------------------

TEST(ImagePairs, AssociationsFilePairsAndStamps) {
  const fs::path dir = test::tempDir();
  write(dir / "depth/1305031102.160407.png", syntheticDepth(8, 6, 0));
  write(dir / "rgb/1305031102.175304.png", syntheticColor(8, 6, 0));
  write(dir / "depth/1305031102.194330.png", syntheticDepth(8, 6, 1));
  write(dir / "rgb/1305031102.211214.png", syntheticColor(8, 6, 1));
  // Without the associations the names do not pair.
  expectPairError([&] { ImagePairSource s(dir.string()); }, "without a colour partner");

  writeText(dir / "associations.txt",
            "# TUM RGB-D associations\n\n"
            "1305031102.175304 rgb/1305031102.175304.png 1305031102.160407 depth/1305031102.160407.png\n"
            "1305031102.211214 rgb/1305031102.211214.png 1305031102.194330 depth/1305031102.194330.png\r\n");
  SourceOptions options;
  options.associations_file = (dir / "associations.txt").string();
  ImagePairSource source(dir.string(), options);
  ASSERT_EQ(source.frameCount(), std::optional<std::size_t>(2));
  Frame f;
  ASSERT_TRUE(source.next(f));
  EXPECT_DOUBLE_EQ(f.stamp, 1305031102.160407);  // the depth stamp
  expectSame(f, syntheticDepth(8, 6, 0), syntheticColor(8, 6, 0));
  ASSERT_TRUE(source.next(f));
  EXPECT_DOUBLE_EQ(f.stamp, 1305031102.194330);
  expectSame(f, syntheticDepth(8, 6, 1), syntheticColor(8, 6, 1));
  EXPECT_FALSE(source.next(f));
}

TEST(ImagePairs, AssociationsErrors) {
  const fs::path dir = test::tempDir();
  write(dir / "depth/1.png", syntheticDepth(8, 6));
  write(dir / "rgb/1.png", syntheticColor(8, 6));
  SourceOptions options;
  options.associations_file = (dir / "a.txt").string();
  writeText(options.associations_file, "1.0 rgb/1.png 1.0 depth/2.png\n");
  expectPairError([&] { ImagePairSource s(dir.string(), options); }, "line 1: ");
  expectPairError([&] { ImagePairSource s(dir.string(), options); }, "depth/2.png does not exist");
  writeText(options.associations_file, "# c\n1.0 rgb/1.png 1.0\n");
  expectPairError([&] { ImagePairSource s(dir.string(), options); }, "line 2: expected 4 fields");
  writeText(options.associations_file, "nan rgb/1.png 1.0 depth/1.png\n");
  expectPairError([&] { ImagePairSource s(dir.string(), options); }, "not a finite number");
  writeText(options.associations_file, "# only a comment\n");
  expectPairError([&] { ImagePairSource s(dir.string(), options); }, "no image pairs");
  options.associations_file = (dir / "missing.txt").string();
  expectPairError([&] { ImagePairSource s(dir.string(), options); }, "missing.txt");
}

// ---- errors --------------------------------------------------------------------------------------

TEST(ImagePairs, MissingAndEmptyFolder) {
  const std::string dir = test::tempDir();
  expectPairError([&] { ImagePairSource s(dir + "/nope"); }, "nope: no such folder");
  expectPairError([&] { ImagePairSource s(dir); }, "no depth images found");
  writeText(fs::path(dir) / "readme.txt", "x");
  expectPairError([&] { ImagePairSource s(dir); }, "no depth images found");
  fs::create_directories(fs::path(dir) / "depth");
  expectPairError([&] { ImagePairSource s(dir); }, "no depth images");
}

TEST(ImagePairs, EightBitDepthIsRefused) {
  const fs::path dir = test::tempDir();
  write(dir / "a_depth.png", cv::Mat(6, 8, CV_8UC1, cv::Scalar(100)));
  ImagePairSource source(dir.string());
  Frame f;
  expectPairError([&] { source.next(f); }, "a_depth.png: depth image is 8-bit; expected 16-bit millimetres");
}

TEST(ImagePairs, ColourDepthIsRefused) {
  const fs::path dir = test::tempDir();
  write(dir / "a_depth.png", cv::Mat(6, 8, CV_16UC3, cv::Scalar(100, 100, 100)));
  ImagePairSource source(dir.string());
  Frame f;
  expectPairError([&] { source.next(f); }, "a_depth.png: depth image has 3 channels");
}

TEST(ImagePairs, UnpairedImagesAreErrors) {
  const fs::path dir = test::tempDir();
  write(dir / "a_depth.png", syntheticDepth(8, 6));
  write(dir / "a_rgb.png", syntheticColor(8, 6));
  write(dir / "b_depth.png", syntheticDepth(8, 6));
  expectPairError([&] { ImagePairSource s(dir.string()); }, "1 depth image(s) without a colour partner, first b_depth.png");
  fs::remove(dir / "b_depth.png");
  write(dir / "c_rgb.png", syntheticColor(8, 6));
  expectPairError([&] { ImagePairSource s(dir.string()); }, "colour image(s) without a depth partner, first c_rgb.png");
  fs::remove(dir / "c_rgb.png");
  write(dir / "a_depth.tiff", syntheticDepth(8, 6));
  expectPairError([&] { ImagePairSource s(dir.string()); }, "two depth images for frame 'a'");
}

TEST(ImagePairs, CorruptImageBytes) {
  expectPairError([] { decodeImagePair("", "", "m.png"); }, "m.png: empty image file");
  expectPairError([] { decodeImagePair("hello world", "", "m.png"); }, "not a PNG, TIFF or JPEG");
  std::vector<uchar> png;
  cv::imencode(".png", syntheticDepth(32, 24), png);
  const std::string truncated(png.begin(), png.begin() + static_cast<long>(png.size() / 2));
  expectPairError([&] { decodeImagePair(truncated, "", "t.png"); }, "t.png: cannot decode image");
  // A forged header asking for 100000 x 100000 pixels is refused before decoding.
  std::string huge(png.begin(), png.end());
  for (int i : {16, 20}) {
    huge[static_cast<std::size_t>(i)] = 0;
    huge[static_cast<std::size_t>(i) + 1] = 0x01;
    huge[static_cast<std::size_t>(i) + 2] = static_cast<char>(0x86);
    huge[static_cast<std::size_t>(i) + 3] = static_cast<char>(0xa0);
  }
  expectPairError([&] { decodeImagePair(huge, "", "h.png"); }, "h.png: image header gives 100000x100000 pixels");
  // Colour bytes are checked as well, naming the same in-memory source.
  expectPairError([&] { decodeImagePair(std::string(png.begin(), png.end()), "GIF89a", "p.png"); }, "not a PNG, TIFF or JPEG");
}

// ---- name stamps ---------------------------------------------------------------------------------

TEST(ImagePairs, StampFromName) {
  EXPECT_NEAR(*stampFromName("frame_20121214T142255.814212"), 1355494975.814212, 1e-6);
  EXPECT_DOUBLE_EQ(*stampFromName("frame_20121214T142255"), 1355494975.0);
  EXPECT_DOUBLE_EQ(*stampFromName("19700101T000000"), 0.0);
  EXPECT_DOUBLE_EQ(*stampFromName("20000229T000000"), 951782400.0);
  EXPECT_DOUBLE_EQ(*stampFromName("1305031102.175304"), 1305031102.175304);
  EXPECT_FALSE(stampFromName("0001"));
  EXPECT_FALSE(stampFromName("seq0_0000_0"));
  EXPECT_FALSE(stampFromName("frame_20121314T142255"));  // month 13
  EXPECT_FALSE(stampFromName("20010229T000000"));        // not a leap year
  EXPECT_FALSE(stampFromName("1.2.3"));
  EXPECT_TRUE(naturalLess("f2", "f10"));
  EXPECT_FALSE(naturalLess("f10", "f2"));
  EXPECT_TRUE(naturalLess("a", "b"));
}

// ---- intrinsics YAML -----------------------------------------------------------------------------

TEST(IntrinsicsYaml, FlatStyle) {
  const Intrinsics k = parseIntrinsicsYaml("fx: 525\nfy: 526.5\ncx: 319.5\ncy: 239.5\nwidth: 640\nheight: 480\n", "k.yaml");
  EXPECT_EQ(k, (Intrinsics{525, 526.5, 319.5, 239.5, 640, 480}));
}

TEST(IntrinsicsYaml, RosCameraInfoStyle) {
  const std::string ros =
      "image_width: 640\nimage_height: 480\ncamera_name: rgb_A00362903124106A\n"
      "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [529.2151, 0, 323.4964, 0, 525.5645, 273.5116, 0, 0, 1]\n"
      "distortion_model: plumb_bob\n"
      "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0, 0, 0, 0, 0]\n";
  EXPECT_EQ(parseIntrinsicsYaml(ros, "cam.yaml"), (Intrinsics{529.2151, 525.5645, 323.4964, 273.5116, 640, 480}));
}

TEST(IntrinsicsYaml, WriteReadRoundTripIsExact) {
  const std::string path = test::tempDir() + "/k.yaml";
  const Intrinsics k{525.123456789012345, 0.1 + 0.2, 319.5, 1.0 / 3.0, 641, 479};
  writeIntrinsicsYaml(path, k);
  EXPECT_EQ(readIntrinsicsYaml(path), k);
  expectPairError([&] { writeIntrinsicsYaml(path, Intrinsics{}); }, path);
  EXPECT_EQ(readIntrinsicsYaml(path), k);  // untouched by the failed write
}

TEST(IntrinsicsYaml, InvalidValuesNameFileAndKey) {
  const std::string base = "fy: 525\ncx: 319.5\ncy: 239.5\nwidth: 640\nheight: 480\n";
  expectPairError([&] { parseIntrinsicsYaml("fx: 0\n" + base, "k.yaml"); }, "k.yaml: key 'fx' must be positive");
  expectPairError([&] { parseIntrinsicsYaml("fx: -525\n" + base, "k.yaml"); }, "k.yaml: key 'fx' must be positive");
  expectPairError([&] { parseIntrinsicsYaml("fx: .nan\n" + base, "k.yaml"); }, "k.yaml: key 'fx' is not finite");
  expectPairError([&] { parseIntrinsicsYaml("fx: .inf\n" + base, "k.yaml"); }, "key 'fx' is not finite");
  expectPairError([&] { parseIntrinsicsYaml("fx: abc\n" + base, "k.yaml"); }, "key 'fx' is not a number");
  expectPairError([&] { parseIntrinsicsYaml(base, "k.yaml"); }, "k.yaml: missing key 'fx'");
  expectPairError([&] { parseIntrinsicsYaml("fx: 1\nfy: 1\ncx: 1\ncy: 1\nwidth: 0\nheight: 480\n", "k.yaml"); },
              "key 'width' must be a positive integer");
  expectPairError([&] { parseIntrinsicsYaml("fx: 1\nfy: 1\ncx: 1\ncy: 1\nwidth: 64.5\nheight: 480\n", "k.yaml"); },
              "key 'width' must be a positive integer");
  expectPairError([&] { parseIntrinsicsYaml("fx: 1\nfy: 1\ncx: 700\ncy: 1\nwidth: 640\nheight: 480\n", "k.yaml"); },
              "key 'cx' = 700");
  expectPairError([&] { parseIntrinsicsYaml("fx: [1]\n" + base, "k.yaml"); }, "key 'fx' must be a number");
  expectPairError([&] { parseIntrinsicsYaml("- 1\n- 2\n", "k.yaml"); }, "not a YAML map");
  expectPairError([&] { parseIntrinsicsYaml("fx: [1\n", "k.yaml"); }, "k.yaml: invalid YAML");
  expectPairError([&] { parseIntrinsicsYaml("camera_matrix: {data: [1,0,1,0,1,1,0,0,1]}\nfx: 1\n", "k.yaml"); }, "mixes");
  expectPairError([&] { parseIntrinsicsYaml("foo: 1\n", "k.yaml"); }, "no intrinsics found");
}

TEST(IntrinsicsYaml, InvalidRosValues) {
  auto ros = [](const std::string& data, const std::string& extra = "") {
    return "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [" + data + "]\n" + extra;
  };
  expectPairError([&] { parseIntrinsicsYaml(ros("0, 0, 320, 0, 525, 240, 0, 0, 1"), "c.yaml"); },
              "c.yaml: key 'camera_matrix.data[0] (fx)' must be positive");
  expectPairError([&] { parseIntrinsicsYaml(ros("525, 0, 320, 0, -5, 240, 0, 0, 1"), "c.yaml"); }, "data[4] (fy)' must be positive");
  expectPairError([&] { parseIntrinsicsYaml(ros("525, 0, .nan, 0, 525, 240, 0, 0, 1"), "c.yaml"); }, "data[2]' is not finite");
  expectPairError([&] { parseIntrinsicsYaml(ros("525, 0, 320, 0, 525, 240, 0, 0"), "c.yaml"); }, "list of 9 numbers");
  expectPairError([&] { parseIntrinsicsYaml(ros("525, 1, 320, 0, 525, 240, 0, 0, 1"), "c.yaml"); }, "skew");
  expectPairError([&] { parseIntrinsicsYaml(ros("525, 0, 320, 0, 525, 240, 0, 0, 1", "distortion_coefficients:\n  data: [0.1, 0, 0, 0, 0]\n"), "c.yaml"); },
              "non-zero lens distortion");
  expectPairError([&] { parseIntrinsicsYaml("image_width: -640\nimage_height: 480\ncamera_matrix: {data: [1,0,1,0,1,1,0,0,1]}\n", "c.yaml"); },
              "key 'image_width' must be a positive integer");
}

TEST(IntrinsicsYaml, BadIntrinsicsFileFailsTheSource) {
  const fs::path dir = test::tempDir();
  write(dir / "depth/0.png", syntheticDepth(8, 6));
  writeText(dir / "intrinsics.yaml", "fx: -1\nfy: 1\ncx: 1\ncy: 1\nwidth: 8\nheight: 6\n");
  expectPairError([&] { ImagePairSource s(dir.string()); }, "intrinsics.yaml: key 'fx' must be positive");
}
