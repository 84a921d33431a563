// `rgbd-people skeleton draw`: bad input and a missing model give one-line errors; on the real
// negatives (shipped model) every frame gets a PNG and a JSON line with no person.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace rgbd_people {
namespace {

std::size_t nonEmptyLines(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) n += !l.empty();
  return n;
}

TEST(SkeletonDrawCli, BadInputAndMissingModel) {
  const std::string dir = test::tempDir();
  test::CliRun r = test::runCli("skeleton draw " + dir + "/absent.pcd --images " + dir + "/img");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("rgbd-people: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("absent.pcd"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/img/skeletons.jsonl"));
  RGBDP_REQUIRE_SHARED("kinect-negatives");
  r = test::runCli("--set skeleton.model=" + dir + "/none.rgbf skeleton draw " + test::sharedData("kinect-negatives") +
                   " --images " + dir + "/img");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("none.rgbf"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/img/skeletons.jsonl"));
}

TEST(SkeletonDrawCli, RealNegativesGiveNoSkeleton) {
  RGBDP_REQUIRE_SHARED("kinect-negatives");
  const std::string dir = test::tempDir();
  const test::CliRun r = test::runCli("skeleton draw " + test::sharedData("kinect-negatives") + " --images " + dir);
  if (r.status == 1 && r.err.find(".rgbf") != std::string::npos) GTEST_SKIP() << "no shipped model: " << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nonEmptyLines(dir + "/skeletons.jsonl"), 3u);
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(dir)) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 3u);
  std::ifstream in(dir + "/skeletons.jsonl");
  for (std::string l; std::getline(in, l);) EXPECT_NE(l.find("\"people\":0,\"skeletons\":[]"), std::string::npos) << l;
  EXPECT_NE(r.err.find("3 frames, 0 people, 0 skeletons"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rgbd_people
