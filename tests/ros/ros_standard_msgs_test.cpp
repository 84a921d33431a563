// The standard people messages (docs/ros.md, "Standard people messages"): the in-tree definitions
// have the upstream packages' md5sums, and tracks and detections fill them as documented.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "rgbd_people_ros/standard_msgs.h"

namespace rgbd_people {
namespace {

namespace ra = ros_adapter;

template <class M>
std::string md5() {
  return ros::message_traits::MD5Sum<M>::value();
}
template <class M>
std::string typeName() {
  return ros::message_traits::DataType<M>::value();
}

// The upstream values, as the upstream packages' generated code carries them (people_msgs 1.2.0,
// spencer_tracking_msgs of spencer_people_tracking, vision_msgs noetic-devel); a node built against
// those packages connects only when these agree.
TEST(StandardMessages, TypesAndMd5sumsAreTheUpstreamOnes) {
  EXPECT_EQ(typeName<people_msgs::People>(), "people_msgs/People");
  EXPECT_EQ(md5<people_msgs::People>(), "18722f4b8db20cc2369740732357847b");
  EXPECT_EQ(md5<people_msgs::Person>(), "0b7c0818b76476f3863bd13f4d59f8df");
  EXPECT_EQ(typeName<people_msgs::PositionMeasurementArray>(), "people_msgs/PositionMeasurementArray");
  EXPECT_EQ(md5<people_msgs::PositionMeasurementArray>(), "59c860d40aa739ec920eb3ad24ae019e");
  EXPECT_EQ(md5<people_msgs::PositionMeasurement>(), "54fa938b4ec28728e01575b79eb0ec7c");
  EXPECT_EQ(typeName<spencer_tracking_msgs::TrackedPersons>(), "spencer_tracking_msgs/TrackedPersons");
  EXPECT_EQ(md5<spencer_tracking_msgs::TrackedPersons>(), "21c0b1a57c4933e68f39aa3802861828");
  EXPECT_EQ(md5<spencer_tracking_msgs::TrackedPerson>(), "28bdd0d6d6551c668e4fde8aecdf1885");
  EXPECT_EQ(typeName<spencer_tracking_msgs::DetectedPersons>(), "spencer_tracking_msgs/DetectedPersons");
  EXPECT_EQ(md5<spencer_tracking_msgs::DetectedPersons>(), "38e416cebb5dfd7363bde91113e7f3bd");
  EXPECT_EQ(md5<spencer_tracking_msgs::DetectedPerson>(), "62855d424a3d5f142c0e8f5f63be52fe");
  EXPECT_EQ(typeName<vision_msgs::Detection3DArray>(), "vision_msgs/Detection3DArray");
  EXPECT_EQ(md5<vision_msgs::Detection3DArray>(), "05c51d9aea1fb4cfdc8effb94f197b6f");
  EXPECT_EQ(md5<vision_msgs::BoundingBox3D>(), "727c83f2b037373b8e968433d9c84ecb");
  EXPECT_EQ(md5<vision_msgs::ObjectHypothesisWithPose>(), "fa1ab3bc7146f53921fa142d631d02db");
}

TrackFrame fourTracks() {
  TrackFrame tf;
  tf.frame = 42;
  tf.stamp = 12.5;
  auto add = [&](int id, TrackState state, bool visible, int detection) {
    Track t;
    t.id = id;
    t.state = state;
    t.visible = visible;
    t.detection = detection;
    t.world_xyz = Eigen::Vector3d(1.0 + id, -0.5 * id, 0.0);
    t.velocity = Eigen::Vector2d(0.0, 0.8);  // walking along +y
    t.covariance = Eigen::Matrix4d::Identity() * 0.01 * id;
    t.covariance(0, 1) = t.covariance(1, 0) = 0.002;
    t.height = 1.72;
    t.confidence = -1.0;
    t.age = 3.25;
    tf.tracks.push_back(t);
  };
  add(1, TrackState::New, true, 0);          // not yet confirmed: not published
  add(2, TrackState::Validated, true, 1);
  add(3, TrackState::Occluded, false, -1);
  add(4, TrackState::Deleted, false, -1);    // gone: not published
  return tf;
}

TEST(StandardMessages, TracksAsPeopleSpencerAndVisionMessages) {
  const TrackFrame tf = fourTracks();
  const double thr = -1.0;  // the track confidence equals it: reliability 0.5
  const people_msgs::People people = ra::toPeople(tf, "map", thr);
  EXPECT_EQ(people.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(people.header.stamp.toSec(), 12.5);
  ASSERT_EQ(people.people.size(), 2u);
  EXPECT_EQ(people.people[0].name, "2");
  EXPECT_EQ(people.people[1].name, "3");
  EXPECT_DOUBLE_EQ(people.people[0].position.x, 3.0);
  EXPECT_DOUBLE_EQ(people.people[0].velocity.y, 0.8);
  EXPECT_DOUBLE_EQ(people.people[0].reliability, 0.5);
  ASSERT_EQ(people.people[0].tagnames.size(), people.people[0].tags.size());
  EXPECT_EQ(people.people[0].tags[0], "validated");
  EXPECT_EQ(people.people[1].tags[0], "occluded");

  std::set<int> started;
  const auto m1 = ra::toPositionMeasurements(tf, "map", thr, started);
  ASSERT_EQ(m1.people.size(), 2u);
  EXPECT_EQ(m1.people[0].object_id, "2");
  EXPECT_EQ(m1.people[0].name, ra::kMeasurementName);
  EXPECT_EQ(m1.people[0].initialization, 1);
  EXPECT_DOUBLE_EQ(m1.people[0].covariance[0], 0.02);
  EXPECT_DOUBLE_EQ(m1.people[0].covariance[1], 0.002);
  EXPECT_DOUBLE_EQ(m1.people[0].covariance[8], ra::kUnsetVariance);
  const auto m2 = ra::toPositionMeasurements(tf, "map", thr, started);
  EXPECT_EQ(m2.people[0].initialization, 0);  // only a track's first measurement starts it

  const auto tracked = ra::toTrackedPersons(tf, "map");
  ASSERT_EQ(tracked.tracks.size(), 2u);
  const auto& a = tracked.tracks[0];
  EXPECT_EQ(a.track_id, 2u);
  EXPECT_TRUE(a.is_matched);
  EXPECT_FALSE(a.is_occluded);
  EXPECT_EQ(a.detection_id, ra::detectionId(42, 1));
  EXPECT_DOUBLE_EQ(a.age.toSec(), 3.25);
  // Heading from the velocity (+y: yaw 90 degrees).
  EXPECT_NEAR(2 * std::atan2(a.pose.pose.orientation.z, a.pose.pose.orientation.w), M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(a.pose.covariance[0], 0.02);
  EXPECT_DOUBLE_EQ(a.pose.covariance[14], ra::kUnsetVariance);  // z
  EXPECT_DOUBLE_EQ(a.twist.twist.linear.y, 0.8);
  EXPECT_DOUBLE_EQ(a.twist.covariance[7], 0.02);
  EXPECT_TRUE(tracked.tracks[1].is_occluded);
  EXPECT_FALSE(tracked.tracks[1].is_matched);

  const auto d3 = ra::toDetection3DArray(tf, "map", thr);
  ASSERT_EQ(d3.detections.size(), 2u);
  ASSERT_EQ(d3.detections[0].results.size(), 1u);
  EXPECT_EQ(d3.detections[0].results[0].id, 2);
  EXPECT_DOUBLE_EQ(d3.detections[0].results[0].score, 0.5);
  EXPECT_DOUBLE_EQ(d3.detections[0].bbox.center.position.z, 0.86);
  EXPECT_DOUBLE_EQ(d3.detections[0].bbox.size.z, 1.72);
  EXPECT_EQ(d3.detections[0].header.frame_id, "map");
}

TEST(StandardMessages, DetectionsAsDetectedPersons) {
  rgbd_people_msgs::DetectionArray a;
  a.header.frame_id = "head_camera_rgb_optical_frame";
  a.header.stamp.fromSec(3.0);
  a.frame_index = 7;
  a.min_confidence = -1.5;
  a.min_confidence_depth = 0.2;
  for (int k = 0; k < 2; ++k) {
    rgbd_people_msgs::Detection d;
    d.position.x = 0.1 * k;
    d.position.z = 2.0 + k;
    d.position_covariance = {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.04};
    d.has_image_confidence = k == 0;
    d.confidence = k == 0 ? -1.5 : 5.0;
    a.detections.push_back(d);
  }
  const auto m = ra::toDetectedPersons(a);
  EXPECT_EQ(m.header.frame_id, a.header.frame_id);
  ASSERT_EQ(m.detections.size(), 2u);
  EXPECT_EQ(m.detections[0].detection_id, 7000u);
  EXPECT_EQ(m.detections[1].detection_id, 7001u);
  EXPECT_EQ(m.detections[0].modality, "rgbd");
  EXPECT_DOUBLE_EQ(m.detections[0].confidence, 0.5);          // at the colour threshold
  EXPECT_GT(m.detections[1].confidence, 0.99);                // far above the depth threshold
  EXPECT_DOUBLE_EQ(m.detections[1].pose.pose.position.z, 3.0);
  EXPECT_DOUBLE_EQ(m.detections[0].pose.covariance[14], 0.04);
  EXPECT_DOUBLE_EQ(m.detections[0].pose.covariance[21], ra::kUnsetVariance);
  EXPECT_DOUBLE_EQ(m.detections[0].pose.pose.orientation.w, 1.0);
  // Confidence maps to 0..1, monotone, finite for any score.
  EXPECT_LT(ra::unitConfidence(-50, 0), 1e-6);
  EXPECT_EQ(ra::unitConfidence(INFINITY, 0), 1.0);
  EXPECT_EQ(ra::unitConfidence(-INFINITY, 0), 0.0);
}

}  // namespace
}  // namespace rgbd_people
