// ROS bags (rgbd_people/io/bag.h): frames of the synthetic world written as a bag and read back
// identical, KTP-style bags written with rosbag directly (16UC1 depth, rgb8 colour, one camera info,
// tf chains), cloud bags, and one-line errors for missing topics and broken files.
#include <gtest/gtest.h>

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/bag.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "rgbd_people_ros/frame_conversions.h"
#include "support/test_support.h"

namespace rgbd_people {
namespace {

namespace fs = std::filesystem;
namespace ra = ros_adapter;
using test::errorOf;

bool sameDepth(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != CV_32FC1 || b.type() != CV_32FC1) return false;
  for (int v = 0; v < a.rows; ++v)
    for (int u = 0; u < a.cols; ++u) {
      const float x = a.at<float>(v, u), y = b.at<float>(v, u);
      if (std::isnan(x) != std::isnan(y) || (!std::isnan(x) && std::memcmp(&x, &y, 4) != 0)) return false;
    }
  return true;
}

struct WorldFrames {
  std::vector<Frame> frames;
  std::vector<FrameTruth> truth;
};

/// Two people in view of a robot driving forward (poses, odometry, truth in every frame).
const char* kTwoPeople = R"(
name: two-people
room: lab
duration: 1.0
robot: {start: [0.5, 0.0, 0], motion: translation, speed: 0.3}
people:
  - id: 1
    start: [3.5, 0.4, 180]
    script:
      - {stand: 1.0}
  - id: 2
    start: [4.2, -0.6, 160]
    script:
      - {walk: [[3.2, -0.9]]}
)";

/// A few QVGA frames of that seeded scene.
WorldFrames worldFrames(std::size_t n) {
  Config c;
  c.sensor.resolution_scale = 0.5;
  sim::World world(sim::parseScenario(kTwoPeople, "two-people.yaml"), c, 2, n);
  WorldFrames out;
  sim::WorldFrame wf;
  while (world.next(wf)) {
    out.frames.push_back(wf.sensor.frame);
    out.frames.back().depth = wf.sensor.frame.depth.clone();
    out.frames.back().color = wf.sensor.frame.color.clone();
    out.truth.push_back(wf.truth);
  }
  return out;
}

std::string writeWorldBag(const WorldFrames& w, const std::string& path, const RosOptions& ros = {}) {
  BagWriter writer(path, ros);
  for (std::size_t i = 0; i < w.frames.size(); ++i) writer.write(w.frames[i], &w.truth[i]);
  EXPECT_EQ(writer.framesWritten(), w.frames.size());
  EXPECT_FALSE(fs::exists(path));  // the temporary name until close
  writer.close();
  return path;
}

TEST(RosBag, WorldFramesRoundTripIdentical) {
  const WorldFrames w = worldFrames(6);
  ASSERT_EQ(w.frames.size(), 6u);
  ASSERT_TRUE(w.frames[0].sensor_pose && w.frames[0].odometry);
  const std::string path = writeWorldBag(w, test::tempDir() + "/world.bag");
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << "temporary file left";

  registerBagSupport();
  auto src = openFrameSource(path);
  ASSERT_EQ(src->frameCount(), std::optional<std::size_t>(6));
  EXPECT_TRUE(src->seekable());
  EXPECT_EQ(src->name(), path);
  Frame f;
  for (std::size_t i = 0; i < 6; ++i) {
    ASSERT_TRUE(src->next(f)) << i;
    const Frame& e = w.frames[i];
    EXPECT_EQ(f.index, static_cast<std::int64_t>(i));
    EXPECT_NEAR(f.stamp, e.stamp, 1e-9);
    EXPECT_EQ(f.frame_id, e.frame_id);
    EXPECT_TRUE(sameDepth(f.depth, e.depth)) << i;
    EXPECT_TRUE(rgbd_people::test::sameBytes(f.color, e.color)) << i;
    EXPECT_EQ(f.depth_intrinsics, e.depth_intrinsics);
    EXPECT_EQ(f.color_intrinsics, e.color_intrinsics);
    ASSERT_TRUE(f.sensor_pose && f.odometry) << i;
    // exact at each stamp; frame 0 (stamp 0, which tf2 reads as "latest") is looked up 1 ns later
    EXPECT_TRUE(f.sensor_pose->isApprox(*e.sensor_pose, i == 0 ? 1e-8 : 1e-12)) << i;
    EXPECT_TRUE(f.odometry->isApprox(*e.odometry, 1e-12)) << i;
  }
  EXPECT_FALSE(src->next(f));
  src->seek(2);
  ASSERT_TRUE(src->next(f));
  EXPECT_EQ(f.index, 2);
  EXPECT_TRUE(sameDepth(f.depth, w.frames[2].depth));
  EXPECT_NE(errorOf([&] { src->seek(7); }).find("cannot seek to frame 7 of 6"), std::string::npos);

  const std::vector<FrameTruth> truth = readBagTruth(path, RosOptions{});
  ASSERT_EQ(truth.size(), 6u);
  std::size_t persons = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    const FrameTruth& a = truth[i];
    const FrameTruth& e = w.truth[i];
    EXPECT_EQ(a.index, static_cast<std::int64_t>(i));
    EXPECT_NEAR(a.stamp, e.stamp, 1e-9);
    ASSERT_EQ(a.persons.size(), e.persons.size());
    for (std::size_t k = 0; k < a.persons.size(); ++k, ++persons) {
      const PersonTruth &p = a.persons[k], &q = e.persons[k];
      EXPECT_EQ(p.id, q.id);
      EXPECT_EQ(p.head_world, q.head_world);
      EXPECT_EQ(p.centroid_world, q.centroid_world);
      EXPECT_EQ(p.head_camera, q.head_camera);
      EXPECT_EQ(p.centroid_camera, q.centroid_camera);
      EXPECT_EQ(p.height, q.height);
      EXPECT_EQ(p.box, q.box);
      EXPECT_EQ(p.visible_fraction, q.visible_fraction);
      EXPECT_EQ(p.occluded, q.occluded);
    }
  }
  EXPECT_GE(persons, 12u);
}

TEST(RosBag, CloudTopicRoundTrip) {
  const WorldFrames w = worldFrames(2);
  RosOptions ros;
  ros.bag_points_topic = "/camera/depth_registered/points";
  const std::string path = writeWorldBag(w, test::tempDir() + "/points.bag", ros);
  SourceOptions options;
  options.ros = ros;
  auto src = openBagSource(path, options);
  Frame f;
  ASSERT_TRUE(src->next(f));
  EXPECT_TRUE(f.hasPoints());
  EXPECT_TRUE(sameDepth(f.depth, w.frames[0].depth));
  cv::Mat small;
  cv::resize(w.frames[0].color, small, f.depth.size(), 0, 0, cv::INTER_AREA);
  EXPECT_TRUE(rgbd_people::test::sameBytes(f.color, small));
  EXPECT_NEAR(f.depth_intrinsics.fx, w.frames[0].depth_intrinsics.fx, 0.05);
  EXPECT_NEAR(f.depth_intrinsics.cy, w.frames[0].depth_intrinsics.cy, 0.05);
  EXPECT_TRUE(f.sensor_pose.has_value());
}

/// A KTP-style bag as openni_launch + a robot would record it: 16UC1 depth at QVGA, rgb8 colour at VGA
/// 12 ms later, one camera info (VGA) on the rgb topic, odometry and a tf chain map -> odom -> base_link
/// -> camera with map -> odom and the camera mount on /tf_static.
std::string writeKtpStyleBag(const std::string& path, int frames) {
  ros::Time::init();
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const Intrinsics vga = Intrinsics::kinectV1();
  Pose mount = Pose::Identity();
  mount.translation() = Eigen::Vector3d(0.1, 0, 1.2);
  mount.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical frame: z forward = base x
  tf2_msgs::TFMessage st;
  geometry_msgs::TransformStamped ms;
  ms.header.stamp = ros::Time(100, 0);
  ms.header.frame_id = "base_link";
  ms.child_frame_id = "camera_rgb_optical_frame";
  ms.transform = ra::transformFromPose(mount);
  st.transforms.push_back(ms);
  ms.header.frame_id = "map";  // a localised robot: map -> odom (identity here) -> base_link -> camera
  ms.child_frame_id = "odom";
  ms.transform = ra::transformFromPose(Pose::Identity());
  st.transforms.push_back(ms);
  bag.write("/tf_static", ros::Time(100, 0), st);
  for (int i = 0; i < frames; ++i) {
    const ros::Time t(100, static_cast<std::uint32_t>(i * 33333333));
    const ros::Time tc = t + ros::Duration(0.012);
    sensor_msgs::Image d;
    d.header.stamp = t;
    d.header.frame_id = "camera_rgb_optical_frame";
    d.width = 320;
    d.height = 240;
    d.encoding = "16UC1";
    d.step = 640;
    d.data.resize(640 * 240);
    for (int p = 0; p < 320 * 240; ++p) {
      const std::uint16_t mm = p % 17 == 0 ? 0 : static_cast<std::uint16_t>(2000 + i * 10 + p % 100);
      d.data[2 * p] = static_cast<std::uint8_t>(mm & 0xff);
      d.data[2 * p + 1] = static_cast<std::uint8_t>(mm >> 8);
    }
    bag.write("/camera/depth_registered/image_raw", t, d);
    sensor_msgs::Image c;
    c.header.stamp = tc;
    c.header.frame_id = d.header.frame_id;
    c.width = 640;
    c.height = 480;
    c.encoding = "rgb8";
    c.step = 1920;
    c.data.assign(1920 * 480, 0);
    for (int p = 0; p < 640 * 480; ++p) c.data[3 * p] = static_cast<std::uint8_t>(i);  // red = frame number
    bag.write("/camera/rgb/image_color", tc, c);
    std_msgs::Header h = c.header;
    bag.write("/camera/rgb/camera_info", tc, ra::cameraInfoFromIntrinsics(vga, h));
    nav_msgs::Odometry odom;
    odom.header.stamp = t;
    odom.header.frame_id = "odom";
    odom.child_frame_id = "base_link";
    Pose o = Pose::Identity();
    o.translation().x() = 0.1 * i;
    odom.pose.pose = ra::poseMsgFromPose(o);
    bag.write("/odom", t, odom);
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped ts;
    ts.header = odom.header;
    ts.child_frame_id = "base_link";
    ts.transform = ra::transformFromPose(o);
    tf.transforms.push_back(ts);
    bag.write("/tf", t, tf);
  }
  bag.close();
  return path;
}

TEST(RosBag, KtpStyleBagPairsColourAndFollowsTheTfChain) {
  const std::string path = writeKtpStyleBag(test::tempDir() + "/ktp.bag", 4);
  SourceOptions options;
  options.ros.world_frame = "map";
  auto src = openBagSource(path, options);
  ASSERT_EQ(src->frameCount(), std::optional<std::size_t>(4));
  Frame f;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(src->next(f));
    EXPECT_NEAR(f.stamp, 100 + i * 0.033333333, 1e-9);
    EXPECT_EQ(f.frame_id, "camera_rgb_optical_frame");
    EXPECT_FLOAT_EQ(f.depth.at<float>(0, 1), static_cast<float>((2000 + i * 10 + 1) * 0.001));
    EXPECT_TRUE(std::isnan(f.depth.at<float>(0, 0)));
    ASSERT_TRUE(f.hasColor());
    EXPECT_EQ(f.color.at<cv::Vec3b>(5, 5), cv::Vec3b(0, 0, static_cast<uchar>(i)));  // paired with its own colour
    EXPECT_EQ(f.color_intrinsics, Intrinsics::kinectV1());
    EXPECT_EQ(f.depth_intrinsics, Intrinsics::kinectV1().resized(320, 240));
    ASSERT_TRUE(f.odometry);
    EXPECT_NEAR(f.odometry->translation().x(), 0.1 * i, 1e-12);
    ASSERT_TRUE(f.sensor_pose);  // map <- odom <- base_link <- camera
    EXPECT_NEAR(f.sensor_pose->translation().x(), 0.1 * i + 0.1, 1e-9);
    EXPECT_NEAR(f.sensor_pose->translation().z(), 1.2, 1e-9);
    EXPECT_NEAR((f.sensor_pose->linear() * Eigen::Vector3d::UnitZ()).x(), 1.0, 1e-9);
  }
  // A pairing window shorter than the 12 ms offset: depth-only frames.
  options.ros.bag_max_pair_interval = 0.01;
  auto strict = openBagSource(path, options);
  ASSERT_TRUE(strict->next(f));
  EXPECT_FALSE(f.hasColor());
  // No tf to the world frame: no sensor pose.
  options.ros.world_frame = "world";
  auto nomap = openBagSource(path, options);
  ASSERT_TRUE(nomap->next(f));
  EXPECT_FALSE(f.sensor_pose.has_value());
  EXPECT_TRUE(readBagTruth(path, options.ros).empty());
}

TEST(RosBag, MissingTopicsAndBrokenFilesGiveOneLineErrors) {
  const std::string dir = test::tempDir();
  const std::string path = writeKtpStyleBag(dir + "/small.bag", 2);
  SourceOptions options;
  options.ros.bag_depth_topic = "/kinect/depth";
  const std::string missing = errorOf([&] { openBagSource(path, options); });
  EXPECT_EQ(missing.rfind(path + ": no topic '/kinect/depth' (ros.bag_depth_topic); the bag holds /camera/depth_registered/image_raw "
                                 "(sensor_msgs/Image), /camera/rgb/camera_info (sensor_msgs/CameraInfo),",
                          0),
            0u)
      << missing;
  EXPECT_EQ(missing.find('\n'), std::string::npos);
  options.ros.bag_depth_topic = "/odom";
  EXPECT_EQ(errorOf([&] { openBagSource(path, options); }),
            path + ": topic /odom holds nav_msgs/Odometry, expected sensor_msgs/Image or sensor_msgs/CompressedImage");
  options = SourceOptions();
  options.ros.bag_color_topic = "/camera/rgb/image_rect";
  EXPECT_NE(errorOf([&] { openBagSource(path, options); }).find("no topic '/camera/rgb/image_rect' (ros.bag_color_topic; empty for depth only)"),
            std::string::npos);
  options = SourceOptions();
  options.ros.bag_camera_info_topic = "/camera/info";
  EXPECT_NE(errorOf([&] { openBagSource(path, options); }).find(path + ": no topic '/camera/info' (ros.bag_camera_info_topic)"),
            std::string::npos);

  // Truncated: the first half of a good bag.
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = dir + "/truncated.bag";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const std::string truncated = errorOf([&] { openBagSource(cut, SourceOptions{}); });
  EXPECT_EQ(truncated.rfind(cut + ": ", 0), 0u) << truncated;
  EXPECT_EQ(truncated.find('\n'), std::string::npos) << truncated;
  const std::string text = dir + "/text.bag";
  std::ofstream(text) << "not a bag\n";
  EXPECT_EQ(errorOf([&] { openBagSource(text, SourceOptions{}); }).rfind(text + ": not a readable ROS bag (", 0), 0u);
  EXPECT_EQ(errorOf([&] { openBagSource(dir + "/none.bag", SourceOptions{}); }), dir + "/none.bag: no such file");
  EXPECT_EQ(errorOf([&] { readBagTruth(cut, RosOptions{}); }).rfind(cut + ": ", 0), 0u);
}

TEST(RosBag, UnclosedWriterLeavesNothingAndKeepsAnExistingBag) {
  const std::string dir = test::tempDir();
  const WorldFrames w = worldFrames(1);
  const std::string path = dir + "/keep.bag";
  std::ofstream(path) << "old";
  {
    BagWriter writer(path, RosOptions{});
    writer.write(w.frames[0]);
  }
  std::ifstream in(path);
  std::string old;
  in >> old;
  EXPECT_EQ(old, "old");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  Frame bad = w.frames[0];
  bad.stamp = -1;
  BagWriter writer(dir + "/bad.bag", RosOptions{});
  EXPECT_EQ(errorOf([&] { writer.write(bad); }),
            bad.source.empty() ? "frame 0: time stamp -1.000000 s is negative (ROS times are >= 0)"
                               : bad.source + ": time stamp -1.000000 s is negative (ROS times are >= 0)");
  const std::string nowhere = dir + "/no/such/folder/x.bag";
  EXPECT_EQ(errorOf([&] { BagWriter(nowhere, RosOptions{}); }).rfind(nowhere + ": cannot write the bag (", 0), 0u);
}

// Bags as robots record them (issue 27): every depth and colour encoding the writer can produce
// reads back, raw or compressed.
TEST(RosBag, EveryDepthAndColourEncodingRoundTrips) {
  const WorldFrames w = worldFrames(3);
  const std::string dir = test::tempDir();
  registerBagSupport();
  for (const char* depth : {"32FC1", "16UC1", "compressedDepth"})
    for (const char* color : {"bgr8", "jpeg", "png"}) {
      RosOptions ros;
      ros.bag_depth_format = depth;
      ros.bag_color_format = color;
      const std::string path = writeWorldBag(w, dir + "/" + depth + "_" + color + ".bag", ros);
      auto src = openFrameSource(path);  // default options: the compressed topics are found
      Frame f;
      for (std::size_t i = 0; i < w.frames.size(); ++i) {
        ASSERT_TRUE(src->next(f)) << depth << " " << color;
        const Frame& e = w.frames[i];
        if (std::string(depth) == "32FC1") {
          EXPECT_TRUE(sameDepth(f.depth, e.depth)) << depth;
        } else {  // millimetres: within half a millimetre, the same pixels missing
          double worst = 0;
          int mismatched = 0;
          for (int v = 0; v < e.depth.rows; ++v)
            for (int u = 0; u < e.depth.cols; ++u) {
              const float a = f.depth.at<float>(v, u), b = e.depth.at<float>(v, u);
              if (std::isnan(a) != std::isnan(b)) ++mismatched;
              else if (!std::isnan(a)) worst = std::max(worst, double(std::abs(a - b)));
            }
          EXPECT_EQ(mismatched, 0) << depth;
          EXPECT_LE(worst, 0.0005 + 1e-6) << depth;
        }
        ASSERT_TRUE(f.hasColor()) << depth << " " << color;
        if (std::string(color) == "jpeg") {
          cv::Mat diff;
          cv::absdiff(f.color, e.color, diff);
          EXPECT_LT(cv::mean(diff)[0], 4.0) << "jpeg";
        } else {
          EXPECT_TRUE(rgbd_people::test::sameBytes(f.color, e.color)) << color;
        }
        EXPECT_EQ(f.depth_intrinsics, e.depth_intrinsics);
      }
    }
}

TEST(RosBag, CompressedDepthOfFloatsDecodesTheInverseDepthQuantisation) {
  // compressed_depth_image_transport's 32FC1 coding: q = A / z + B, z = A / (q - B); 0 = missing.
  const float A = 100.0f * 101.0f, B = 1.0f - A / 10.0f;
  cv::Mat q(2, 3, CV_16UC1);
  const float z[6] = {0.5f, 1.0f, 2.5f, 4.0f, 7.5f, 0.0f};
  for (int i = 0; i < 6; ++i) q.at<std::uint16_t>(i / 3, i % 3) = z[i] > 0 ? std::uint16_t(A / z[i] + B) : 0;
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", q, png));
  sensor_msgs::CompressedImage msg;
  msg.format = "32FC1; compressedDepth png";
  msg.data.assign(12, 0);
  std::memcpy(msg.data.data() + 4, &A, 4);
  std::memcpy(msg.data.data() + 8, &B, 4);
  msg.data.insert(msg.data.end(), png.begin(), png.end());
  const cv::Mat d = ra::depthFromImage(ra::imageFromCompressed(msg, "/depth/compressedDepth"), "/depth");
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(d.at<float>(i / 3, i % 3), z[i], 0.01 * z[i] * z[i]) << z[i];
  EXPECT_TRUE(std::isnan(d.at<float>(1, 2)));
  // Bad input: one line naming the topic.
  msg.format = "16UC1; compressedDepth rvl";
  EXPECT_NE(errorOf([&] { ra::imageFromCompressed(msg, "/d"); }).find("/d: compressedDepth rvl is not supported"), std::string::npos);
  msg.format = "16UC1; compressedDepth png";
  msg.data.resize(8);
  EXPECT_NE(errorOf([&] { ra::imageFromCompressed(msg, "/d"); }).find("truncated header"), std::string::npos);
  sensor_msgs::CompressedImage jpeg;
  jpeg.format = "jpeg";
  jpeg.data = {1, 2, 3, 4};
  EXPECT_NE(errorOf([&] { ra::imageFromCompressed(jpeg, "/c"); }).find("/c: compressed image (format 'jpeg') does not decode"),
            std::string::npos);
}

// A robot's bag: its own topic names, compressed depth and colour, colour 0.2 s late, no tf. Read
// with no option: every topic found, the colour paired (default gap 0.25 s), info says how.
TEST(RosBag, ARobotsBagIsReadWithoutOptions) {
  const WorldFrames w = worldFrames(12);
  RosOptions ros;
  ros.bag_depth_topic = "/head_camera/depth/image_raw";
  ros.bag_color_topic = "/head_camera/rgb/image_raw";
  ros.bag_camera_info_topic = "/head_camera/rgb/camera_info";
  ros.bag_depth_format = "compressedDepth";
  ros.bag_color_format = "jpeg";
  ros.bag_color_delay = 0.2;
  ros.bag_write_tf = false;
  const std::string path = writeWorldBag(w, test::tempDir() + "/robot.bag", ros);
  const BagLayout layout = inspectBag(path, RosOptions{});
  EXPECT_EQ(layout.ros.bag_depth_topic, "/head_camera/depth/image_raw/compressedDepth");
  EXPECT_EQ(layout.ros.bag_color_topic, "/head_camera/rgb/image_raw/compressed");
  EXPECT_EQ(layout.ros.bag_camera_info_topic, "/head_camera/rgb/camera_info");
  ASSERT_EQ(layout.picked.size(), 3u);
  EXPECT_NE(layout.picked[0].find("depth: /head_camera/depth/image_raw/compressedDepth"), std::string::npos) << layout.picked[0];
  EXPECT_EQ(layout.depth_frames, 12u);
  EXPECT_EQ(layout.paired_frames, 12u);
  EXPECT_NEAR(layout.max_gap, 0.2, 1e-6);
  bool depth_listed = false;
  for (const BagTopic& t : layout.topics)
    if (t.topic == "/head_camera/depth/image_raw/compressedDepth") {
      depth_listed = true;
      EXPECT_EQ(t.role, "depth");
      EXPECT_EQ(t.encoding, "16UC1; compressedDepth png");
      EXPECT_EQ(t.messages, 12u);
    }
  EXPECT_TRUE(depth_listed);
  auto src = openBagSource(path, SourceOptions{});
  Frame f;
  std::size_t with_color = 0;
  while (src->next(f)) {
    with_color += f.hasColor();
    EXPECT_FALSE(f.sensor_pose.has_value());  // no tf in the bag
  }
  EXPECT_EQ(with_color, 12u);
  // A narrower gap than the colour's latency: the first frames have no colour within it.
  SourceOptions strict;
  strict.ros.bag_max_pair_interval = 0.1;
  EXPECT_EQ(inspectBag(path, strict.ros).paired_frames, 12u - 3u);  // depth at 0, 1/30, 2/30 s: colour from 0.2 s on
}

// Several topics of one kind: the reader does not guess; the error names them and the option.
TEST(RosBag, AmbiguousTopicsAreNamed) {
  const WorldFrames w = worldFrames(2);
  const std::string dir = test::tempDir();
  RosOptions ros;
  ros.bag_color_topic = "/cam/rgb/image_raw";
  ros.bag_depth_topic = "/cam/depth/image_raw";
  const std::string path = writeWorldBag(w, dir + "/two_colour.bag", ros);
  {  // a second colour stream on another topic
    rosbag::Bag bag(path, rosbag::bagmode::Append);
    std_msgs::Header h = ra::headerOf(w.frames[0]);
    bag.write("/cam/ir/image", std::max(h.stamp, ros::TIME_MIN), ra::colorToImage(w.frames[0].color, h));
  }
  const std::string e = errorOf([&] { openBagSource(path, SourceOptions{}); });
  EXPECT_NE(e.find("several color image topics (/cam/ir/image, /cam/rgb/image_raw): choose one with --topics color=TOPIC"),
            std::string::npos)
      << e;
  // Named: no question.
  SourceOptions named;
  named.ros.bag_color_topic = "/cam/rgb/image_raw";
  named.ros.bag_depth_topic = "/cam/depth/image_raw";
  EXPECT_NO_THROW(openBagSource(path, named));
  // A raw topic and its compressed twin are one stream: the raw one is read.
  RosOptions twin = ros;
  twin.bag_color_format = "png";
  const std::string both = writeWorldBag(w, dir + "/twin.bag", twin);
  {
    rosbag::Bag bag(both, rosbag::bagmode::Append);
    for (const Frame& f : w.frames) {
      std_msgs::Header h = ra::headerOf(f);
      bag.write("/cam/rgb/image_raw", std::max(h.stamp, ros::TIME_MIN), ra::colorToImage(f.color, h));
    }
  }
  SourceOptions d;
  d.ros.bag_depth_topic = "/cam/depth/image_raw";
  EXPECT_EQ(inspectBag(both, d.ros).ros.bag_color_topic, "/cam/rgb/image_raw");
}

// Gravity (issue 27): a sensor_msgs/Imu topic gives each frame its up direction, in the camera frame.
TEST(RosBag, AnImuTopicGivesEachFrameItsUp) {
  WorldFrames w = worldFrames(8);
  const Eigen::Vector3d up = Eigen::Vector3d(0.05, -0.97, 0.24).normalized();  // pitched up ~14 deg
  for (Frame& f : w.frames) f.up = up;
  const std::string dir = test::tempDir();
  const std::string path = writeWorldBag(w, dir + "/imu.bag");
  const BagLayout layout = inspectBag(path, RosOptions{});
  EXPECT_EQ(layout.ros.bag_imu_topic, "/imu");
  bool said = false;
  for (const std::string& p : layout.picked) said |= p.rfind("imu: /imu (the bag's only sensor_msgs/Imu topic", 0) == 0;
  EXPECT_TRUE(said);
  auto src = openBagSource(path, SourceOptions{});
  Frame f;
  std::size_t with_up = 0;
  while (src->next(f)) {
    ASSERT_TRUE(f.up) << f.source;
    EXPECT_LT((*f.up - up).norm(), 1e-9);
    ++with_up;
  }
  EXPECT_EQ(with_up, 8u);

  // An IMU with a frame of its own: rotated into the camera frame by the bag's tf, or not used.
  auto imuBag = [&](const std::string& name, bool with_tf, bool second_topic) {
    RosOptions ros;
    ros.bag_write_tf = false;
    WorldFrames plain = worldFrames(3);
    const std::string p = writeWorldBag(plain, dir + "/" + name, ros);
    rosbag::Bag bag(p, rosbag::bagmode::Append);
    // imu_link: x forward, y left, z up of a level camera (optical: x right, y down, z forward).
    Eigen::Matrix3d camera_from_imu;
    camera_from_imu << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    const Eigen::Vector3d up_imu = camera_from_imu.transpose() * up;
    for (const Frame& fr : plain.frames) {
      sensor_msgs::Imu imu;
      imu.header = ra::headerOf(fr);
      imu.header.frame_id = "imu_link";
      imu.linear_acceleration.x = 9.81 * up_imu.x();
      imu.linear_acceleration.y = 9.81 * up_imu.y();
      imu.linear_acceleration.z = 9.81 * up_imu.z();
      const ros::Time t = std::max(imu.header.stamp, ros::TIME_MIN);
      bag.write("/camera/imu", t, imu);
      if (second_topic) bag.write("/base/imu", t, imu);
    }
    if (with_tf) {
      Pose T = Pose::Identity();
      T.linear() = camera_from_imu;
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(ra::stampedTransform(ros::Time(0), plain.frames[0].frame_id, "imu_link", T));
      bag.write("/tf_static", ros::TIME_MIN, tf);
    }
    return p;
  };
  {
    auto s = openBagSource(imuBag("imu_tf.bag", true, false), SourceOptions{});
    ASSERT_TRUE(s->next(f));
    ASSERT_TRUE(f.up);
    EXPECT_LT((*f.up - up).norm(), 1e-6);
  }
  {
    const std::string p = imuBag("imu_no_tf.bag", false, false);
    const BagLayout l = inspectBag(p, RosOptions{});
    bool noted = false;
    for (const std::string& line : l.picked) noted |= line.find("imu: no tf from imu_link to the camera frame") == 0;
    EXPECT_TRUE(noted);
    auto s = openBagSource(p, SourceOptions{});
    ASSERT_TRUE(s->next(f));
    EXPECT_FALSE(f.up);
  }
  const std::string two = imuBag("two_imus.bag", true, true);
  const std::string e = errorOf([&] { openBagSource(two, SourceOptions{}); });
  EXPECT_NE(e.find("several sensor_msgs/Imu topics (/base/imu, /camera/imu): choose one with --topics imu=TOPIC"), std::string::npos) << e;
  SourceOptions named;
  named.ros.bag_imu_topic = "/camera/imu";
  EXPECT_NO_THROW(openBagSource(two, named));
}

}  // namespace
}  // namespace rgbd_people
