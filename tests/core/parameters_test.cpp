#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "rgbd_people/core/error.h"
#include "rgbd_people/config/config.h"
#include "support/test_support.h"

using namespace rgbd_people;

TEST(Parameters, KeysAreUniqueAndDocumented) {
  std::set<std::string> keys;
  for (const ParameterInfo& p : listParameters()) {
    EXPECT_TRUE(keys.insert(p.key).second) << "duplicate key " << p.key;
    EXPECT_FALSE(p.description.empty()) << p.key;
    EXPECT_FALSE(p.source.empty()) << p.key;
  }
  EXPECT_TRUE(keys.count("io.depth_scale"));
}

TEST(Parameters, DocsTableMatchesTheCode) {
  // docs/parameters.md carries the generated table between two markers; regenerate it with
  // `rgbd-people config dump --markdown` when a default changes.
  std::ifstream in(test::sourcePath("docs/parameters.md"));
  ASSERT_TRUE(in) << "docs/parameters.md missing";
  std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string begin = "<!-- BEGIN PARAMETERS -->\n", end = "<!-- END PARAMETERS -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), parametersMarkdown())
      << "docs/parameters.md is out of date: paste the output of `rgbd-people config dump --markdown`";
}

TEST(Parameters, YamlRoundTrip) {
  Config c;
  c.io.depth_scale = 0.0001;
  c.output.video_fps = 15;
  Config d;
  loadConfigText(dumpConfigYaml(c), "dump", d);
  EXPECT_EQ(d.io.depth_scale, 0.0001);
  EXPECT_EQ(d.output.video_fps, 15);
  EXPECT_EQ(d.io.kinect_width, 640);
}

TEST(Parameters, PartialFileKeepsDefaults) {
  Config c;
  loadConfigText("io:\n  kinect_fx: 580\n", "cfg.yaml", c);
  EXPECT_EQ(c.io.kinect_fx, 580);
  EXPECT_EQ(c.io.kinect_fy, 525);
  loadConfigText("", "empty.yaml", c);
  EXPECT_EQ(c.io.kinect_fx, 580);
}

TEST(Parameters, BadFilesNameFileAndKey) {
  Config c;
  auto message = [&](const std::string& yaml) {
    try {
      loadConfigText(yaml, "cfg.yaml", c);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("io:\n  nope: 1\n"),
            "cfg.yaml (io.nope): unknown parameter (rgbd-people config dump lists them all)");
  EXPECT_EQ(message("io:\n  kinect_fx: abc\n"), "cfg.yaml (io.kinect_fx): 'abc' is not a valid double (finite number)");
  EXPECT_EQ(message("io:\n  kinect_fx: .nan\n"), "cfg.yaml (io.kinect_fx): '.nan' is not a valid double (finite number)");
  EXPECT_EQ(message("io:\n  kinect_width: 1.5\n"), "cfg.yaml (io.kinect_width): '1.5' is not a valid int");
  EXPECT_NE(message("io: [1, 2\n").find("cfg.yaml: not valid YAML"), std::string::npos);
  EXPECT_EQ(message("- a\n"), "cfg.yaml: a config file must be a map of sections (io:, output:, ...)");
  EXPECT_EQ(c.io.kinect_fx, 525);  // nothing half-applied
  EXPECT_THROW(loadConfigFile("/nonexistent/cfg.yaml", c), Error);
}

TEST(Parameters, SetOverrides) {
  Config c;
  setParameter(c, "output.topview_margin=2.5");
  EXPECT_EQ(c.output.topview_margin, 2.5);
  EXPECT_THROW(setParameter(c, "output.topview_margin"), Error);
  EXPECT_THROW(setParameter(c, "output.nothing=1"), Error);
  EXPECT_THROW(setParameter(c, "io.kinect_fx=x"), Error);
}

TEST(Parameters, EnumerationsAndNumberListsByName) {
  Config c;
  setParameter(c, "ground.mode=fixed");
  setParameter(c, "ground.coefficients=0, -1, 0, 1.2");
  setParameter(c, "tracker.world_frame=sensor_pose");
  EXPECT_EQ(c.ground.mode, GroundMode::Fixed);
  ASSERT_TRUE(c.ground.coefficients.has_value());
  EXPECT_EQ((*c.ground.coefficients)[3], 1.2);
  EXPECT_EQ(c.tracker.world_frame, WorldFrameMode::SensorPose);
  // The dump writes them back by name and loads again into the same values.
  Config d;
  loadConfigText(dumpConfigYaml(c), "dump", d);
  EXPECT_EQ(d.ground.mode, GroundMode::Fixed);
  EXPECT_EQ(d.ground.coefficients, c.ground.coefficients);
  EXPECT_EQ(d.tracker.world_frame, WorldFrameMode::SensorPose);
  EXPECT_EQ(test::errorOf([&] { setParameter(c, "ground.mode=magic"); }),
            "--set ground.mode=magic: 'magic': must be auto, locked, fixed, points or mount");
  EXPECT_EQ(test::errorOf([&] { setParameter(c, "ground.coefficients=1,2,3"); }),
            "--set ground.coefficients=1,2,3: '1,2,3': expected 4 numbers, got 3");
  EXPECT_EQ(test::errorOf([&] { setParameter(c, "ground.coefficients", "1,x,3,4"); }),
            "ground: coefficients: \"x\" is not a finite number (got '1,x,3,4')");
  setParameter(c, "ground.coefficients=");  // empty: no plane
  EXPECT_FALSE(c.ground.coefficients.has_value());
}

TEST(Parameters, ValidationNamesEveryValueOutOfRangeWithItsKey) {
  Config c;
  EXPECT_TRUE(configProblems(c).empty());
  EXPECT_NO_THROW(validate(c));
  c.detector.voxel_size = 0;
  c.reid_track.vote_fraction = 2;
  const std::vector<std::string> p = configProblems(c);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], "detector.voxel_size: must lie in [0.005, 0.5] m");
  EXPECT_EQ(p[1].rfind("reid_track.vote_fraction: ", 0), 0u) << p[1];
  EXPECT_EQ(test::errorOf([&] { validate(c); }), "config: detector.voxel_size: must lie in [0.005, 0.5] m");
}
