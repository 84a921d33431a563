// The tracker on generated detections: identities through a crossing, the confidence policy, the
// track states and timeouts, bad input, several sensors.
#include "rgbd_people/track/tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "rgbd_people/core/error.h"

namespace rgbd_people::track {
namespace {

// A detection of a person at world (x, y) seen by the identity camera (world = camera coordinates).
Detection det(const Eigen::Vector2d& xy, double confidence, const std::vector<cv::Vec3b>& colors = {}) {
  Detection d;
  d.camera_xyz = Eigen::Vector3d(xy.x(), xy.y(), 1.6);
  d.world_xyz = d.camera_xyz;
  d.confidence = confidence;
  d.height = 1.75;
  d.box = cv::Rect2d(100, 50, 60, 120);
  d.colors = colors;
  return d;
}

std::vector<cv::Vec3b> clothes(std::mt19937& rng, cv::Vec3b top, cv::Vec3b bottom, int n = 150) {
  std::normal_distribution<double> noise(0.0, 12.0);
  std::vector<cv::Vec3b> c;
  for (int i = 0; i < n; ++i) {
    const cv::Vec3b& base = i < n * 3 / 5 ? top : bottom;
    cv::Vec3b v;
    for (int k = 0; k < 3; ++k) v[k] = cv::saturate_cast<uchar>(base[k] + noise(rng));
    c.push_back(v);
  }
  return c;
}

TrackerInput input(std::int64_t frame, double stamp, std::vector<Detection> dets) {
  TrackerInput in;
  in.detections.frame = frame;
  in.detections.stamp = stamp;
  in.detections.detections = std::move(dets);
  in.min_confidence = -1.0;
  return in;
}

// Index of the live track nearest to xy (or -1).
int nearestId(const TrackFrame& f, const Eigen::Vector2d& xy, double max_distance = 0.5) {
  int id = -1;
  double best = max_distance;
  for (const Track& t : f.tracks) {
    if (t.state == TrackState::Deleted || t.state == TrackState::New) continue;
    const double d = (t.world_xyz.head<2>() - xy).norm();
    if (d < best) {
      best = d;
      id = t.id;
    }
  }
  return id;
}

constexpr double kGreen = 0.5, kYellow = -0.6, kRed = -0.9;  // zones around threshold -1.0

TEST(Tracker, TwoPeopleCrossingKeepTheirIds) {
  for (const std::string appearance : {"online", "none"}) {
    TrackerOptions o;
    setOption(o, "tracker", "appearance", appearance);
    Tracker tracker(o);
    std::mt19937 rng(42);
    std::normal_distribution<double> jitter(0.0, 0.03);
    std::uniform_real_distribution<double> period(0.030, 0.037);
    double t = 0;
    int id_a = -1, id_b = -1;
    for (int k = 0; k < 150; ++k) {
      t += period(rng);
      // A walks diagonally one way, B the other; they cross at (3, 0) at t = 2.5 s.
      const double s = t / 5.0;
      const Eigen::Vector2d a(2.0 + 2.0 * s, -2.0 + 4.0 * s), b(4.0 - 2.0 * s, -2.0 + 4.0 * s);
      std::vector<Detection> dets;
      const Eigen::Vector2d na(jitter(rng), jitter(rng)), nb(jitter(rng), jitter(rng));
      dets.push_back(det(a + na, kGreen, clothes(rng, {30, 30, 200}, {120, 40, 20})));
      // B is hidden behind A for ~0.3 s around the crossing.
      if (std::abs(t - 2.5) > 0.15) dets.push_back(det(b + nb, kGreen, clothes(rng, {230, 230, 230}, {20, 20, 20})));
      const TrackFrame f = tracker.update(input(k, t, dets));
      if (k == 10) {
        id_a = nearestId(f, a);
        id_b = nearestId(f, b);
        ASSERT_GT(id_a, 0);
        ASSERT_GT(id_b, 0);
        ASSERT_NE(id_a, id_b);
      }
      if (k > 10 && std::abs(t - 2.5) > 0.6) {
        ASSERT_EQ(nearestId(f, a), id_a) << appearance << " frame " << k;
        ASSERT_EQ(nearestId(f, b), id_b) << appearance << " frame " << k;
      }
    }
    EXPECT_EQ(tracker.stats().tracks_created, 2u) << appearance;
  }
}

TEST(Tracker, OnlyGreenDetectionsStartTracksAndNewTracksNeedValidation) {
  TrackerOptions o;
  Tracker tracker(o);
  const Eigen::Vector2d p(3, 0);
  TrackFrame f = tracker.update(input(0, 0.0, {det(p, kYellow)}));
  EXPECT_TRUE(f.tracks.empty()) << "a yellow detection started a track";
  f = tracker.update(input(1, 0.033, {det(p, kGreen)}));
  ASSERT_EQ(f.tracks.size(), 1u);
  EXPECT_EQ(f.tracks[0].state, TrackState::New);
  f = tracker.update(input(2, 0.066, {det(p, kYellow)}));  // yellow detections are associated
  EXPECT_EQ(f.tracks[0].state, TrackState::New);
  f = tracker.update(input(3, 0.1, {det(p, kRed)}));
  ASSERT_EQ(f.tracks.size(), 1u);
  EXPECT_EQ(f.tracks[0].state, TrackState::Validated) << "3 associations validate";
  EXPECT_TRUE(f.tracks[0].visible);
}

TEST(Tracker, TooManyRedAssociationsRequireAYellowOne) {
  TrackerOptions o;
  o.max_consecutive_red = 3;
  Tracker tracker(o);
  const Eigen::Vector2d p(3, 0);
  double t = 0;
  std::int64_t k = 0;
  for (int i = 0; i < 4; ++i, t += 0.033) tracker.update(input(k++, t, {det(p, kGreen)}));
  for (int i = 0; i < 3; ++i, t += 0.033) {
    const TrackFrame f = tracker.update(input(k++, t, {det(p, kRed)}));
    ASSERT_TRUE(f.tracks.at(0).visible) << "red association " << i;
  }
  TrackFrame f = tracker.update(input(k++, t, {det(p, kRed)}));
  t += 0.033;
  EXPECT_FALSE(f.tracks.at(0).visible) << "a 4th red detection was associated";
  EXPECT_EQ(f.tracks.at(0).state, TrackState::Occluded);
  f = tracker.update(input(k++, t, {det(p, kYellow)}));
  t += 0.033;
  EXPECT_TRUE(f.tracks.at(0).visible);
  EXPECT_EQ(f.tracks.at(0).state, TrackState::Validated);
  f = tracker.update(input(k++, t, {det(p, kRed)}));
  EXPECT_TRUE(f.tracks.at(0).visible) << "the yellow one reset the red count";
  EXPECT_EQ(tracker.stats().tracks_created, 1u);
}

TEST(Tracker, TimeoutsDeleteTracksAndReportThemOnce) {
  TrackerOptions o;
  o.new_timeout = 0.5;
  o.occluded_timeout = 1.0;
  Tracker tracker(o);
  // A false track: one green detection, then nothing.
  tracker.update(input(0, 0.0, {det({5, 1}, kGreen)}));
  TrackFrame f = tracker.update(input(1, 0.4, {}));
  ASSERT_EQ(f.tracks.size(), 1u);
  EXPECT_EQ(f.tracks[0].state, TrackState::New);
  f = tracker.update(input(2, 0.6, {}));
  ASSERT_EQ(f.tracks.size(), 1u);
  EXPECT_EQ(f.tracks[0].state, TrackState::Deleted);
  f = tracker.update(input(3, 0.7, {}));
  EXPECT_TRUE(f.tracks.empty());
  // A validated track occluded: kept (occluded) for occluded_timeout, then deleted.
  double t = 1.0;
  for (int i = 0; i < 5; ++i, t += 0.033) tracker.update(input(4 + i, t, {det({3, 0}, kGreen)}));
  const double last = t - 0.033;
  f = tracker.update(input(20, last + 0.9, {}));
  ASSERT_EQ(f.tracks.size(), 1u);
  EXPECT_EQ(f.tracks[0].state, TrackState::Occluded);
  EXPECT_FALSE(f.tracks[0].visible);
  f = tracker.update(input(21, last + 1.1, {}));
  EXPECT_EQ(f.tracks.at(0).state, TrackState::Deleted);
  EXPECT_EQ(tracker.stats().tracks_deleted, 2u);
}

TEST(Tracker, BadInputIsLoggedAndSurvived) {
  Tracker tracker;
  std::vector<std::string> log;
  tracker.setLogger([&](const std::string& m) { log.push_back(m); });
  tracker.update(input(0, 1.0, {det({3, 0}, kGreen)}));
  // NaN position and NaN confidence: dropped, the good one kept.
  Detection bad = det({3, 0}, kGreen);
  bad.camera_xyz.x() = std::nan("");
  Detection bad2 = det({3, 0}, std::nan(""));
  TrackFrame f = tracker.update(input(1, 1.033, {bad, bad2, det({3, 0}, kGreen)}));
  EXPECT_EQ(tracker.stats().invalid_detections, 2u);
  ASSERT_EQ(f.tracks.size(), 1u);
  EXPECT_TRUE(f.tracks[0].visible);
  ASSERT_GE(log.size(), 2u);
  EXPECT_NE(log[0].find("non-finite"), std::string::npos) << log[0];
  // A stamp going backwards: dropped with a log line, tracks unchanged.
  const std::size_t before = log.size();
  f = tracker.update(input(2, 0.5, {det({9, 9}, kGreen)}));
  EXPECT_EQ(tracker.stats().late_frames, 1u);
  ASSERT_EQ(log.size(), before + 1);
  EXPECT_NE(log.back().find("older than"), std::string::npos) << log.back();
  EXPECT_EQ(f.tracks.size(), 1u);
  // A NaN stamp.
  tracker.update(input(3, std::nan(""), {det({3, 0}, kGreen)}));
  EXPECT_EQ(tracker.stats().invalid_frames, 1u);
  // An empty frame and a long gap (the sensor stopped): logged, no crash, track predicted.
  f = tracker.update(input(4, 1.066, {}));
  EXPECT_EQ(f.tracks.size(), 1u);
  f = tracker.update(input(5, 4.0, {}));
  EXPECT_EQ(tracker.stats().gaps, 1u);
  EXPECT_NE(log.back().find("stopped"), std::string::npos) << log.back();
}

TEST(Tracker, VelocityCanBeLeftOutOfTheMeasurement) {
  TrackerOptions o;
  o.use_velocity = false;
  Tracker tracker(o);
  int id = -1;
  for (int k = 0; k < 60; ++k) {
    const double t = k / 30.0;
    const TrackFrame f = tracker.update(input(k, t, {det({2.0 + 1.0 * t, 0.5}, kGreen)}));
    ASSERT_EQ(f.tracks.size(), 1u);
    if (k == 0) id = f.tracks[0].id;
    EXPECT_EQ(f.tracks[0].id, id);
  }
  const Track tr = tracker.tracks().at(0);
  EXPECT_NEAR(tr.velocity.x(), 1.0, 0.15);
}

TEST(Tracker, OptionsAreValidated) {
  auto expectKey = [](TrackerOptions o, const std::string& key) {
    try {
      Tracker t(o);
      ADD_FAILURE() << key << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  TrackerOptions o;
  o.gate_probability = 1.0;
  expectKey(o, "gate_probability");
  o = {};
  o.appearance = static_cast<AppearanceMode>(99);
  expectKey(o, "appearance");
  o = {};
  o.world_frame = static_cast<WorldFrameMode>(99);
  expectKey(o, "world_frame");
  o = {};
  o.green_offset = 0.0;
  expectKey(o, "green_offset");
  o = {};
  o.position_std = std::nan("");
  expectKey(o, "position_std");
}

// A test appearance term: the cost is 0 when the detection's sensor_id names the track's label.
class LabelTerm final : public AppearanceTerm {
 public:
  std::string name() const override { return "label"; }
  void beginFrame(const std::vector<Detection>& d) override {
    dets = d;
    ++frames;
  }
  double cost(int id, std::size_t j) const override {
    auto it = labels.find(id);
    return it != labels.end() && it->second == dets[j].sensor_id ? 0.0 : 1.0;
  }
  void addTrack(int id, std::size_t j) override { labels[id] = dets[j].sensor_id; }
  void learn(int, std::size_t, const std::vector<std::size_t>& others) override { negatives += others.size(); }
  void removeTrack(int id) override { labels.erase(id); }
  std::vector<Detection> dets;
  std::map<int, std::string> labels;
  int frames = 0;
  std::size_t negatives = 0;
};

TEST(Tracker, PluggableAppearanceTermDecidesAmbiguousAssociations) {
  TrackerOptions o;
  o.appearance = AppearanceMode::None;
  Tracker tracker(o);
  auto term = std::make_unique<LabelTerm>();
  LabelTerm* lt = term.get();
  tracker.addAppearanceTerm(std::move(term), 100.0);
  auto labelled = [](Eigen::Vector2d p, const std::string& l) {
    Detection d = det(p, kGreen);
    d.sensor_id = l;
    d.box.x = l == "a" ? 100 : 300;
    return d;
  };
  tracker.update(input(0, 0.0, {labelled({3, 0}, "a"), labelled({3, 0.6}, "b")}));
  for (int k = 1; k < 5; ++k)
    tracker.update(input(k, k * 0.033, {labelled({3, 0}, "a"), labelled({3, 0.6}, "b")}));
  // Both jump to the middle: motion alone cannot tell them apart; the labels swap their positions.
  const TrackFrame f = tracker.update(input(5, 0.632, {labelled({3, 0.35}, "a"), labelled({3, 0.25}, "b")}));
  std::map<int, double> box_x;
  for (const Track& t : f.tracks)
    if (t.visible) box_x[t.id] = t.box.x;
  ASSERT_EQ(box_x.size(), 2u);
  EXPECT_EQ(box_x.begin()->second, 100) << "track a took b's detection";
  EXPECT_EQ(box_x.rbegin()->second, 300);
  EXPECT_GT(lt->frames, 5);
  EXPECT_GT(lt->negatives, 0u);
}

TEST(FrameFuser, OrdersFramesOfSeveralSensorsAndDropsLateOnes) {
  FrameFuser fuser(0.1);
  auto in = [](double s, const std::string& id) {
    TrackerInput i;
    i.detections.stamp = s;
    i.detections.sensor_id = id;
    return i;
  };
  std::vector<double> out;
  auto take = [&](std::vector<TrackerInput> v) {
    for (auto& i : v) out.push_back(i.detections.stamp);
  };
  take(fuser.push(in(1.00, "a")));
  take(fuser.push(in(1.03, "b")));
  take(fuser.push(in(1.01, "c")));  // arrives out of order, within the delay
  EXPECT_TRUE(out.empty());
  take(fuser.push(in(1.12, "a")));  // releases everything <= 1.02
  EXPECT_EQ(out, std::vector<double>({1.00, 1.01}));
  bool late = false;
  take(fuser.push(in(1.005, "b"), &late));  // older than what was released
  EXPECT_TRUE(late);
  EXPECT_EQ(fuser.lateCount(), 1u);
  take(fuser.flush());
  EXPECT_EQ(out, std::vector<double>({1.00, 1.01, 1.03, 1.12}));
}

TEST(Tracker, FusesTwoSensorsWithTheirOwnExtrinsics) {
  // Sensor a at the origin looking along +x of the world; sensor b 4 m further, turned 180 degrees.
  // Both see the same person at world (2, 0.5): one track, at the right place.
  Pose a = Pose::Identity();
  Pose b = Pose::Identity();
  b.translation() = Eigen::Vector3d(4, 0, 0);
  b.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Tracker tracker;
  FrameFuser fuser(0.05);
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 0.02);
  std::vector<TrackFrame> frames;
  for (int k = 0; k < 60; ++k) {
    const double t = k / 30.0;
    const Eigen::Vector3d person(2.0 + 0.3 * t, 0.5, 1.6);
    for (int s = 0; s < 2; ++s) {
      const Pose& T = s == 0 ? a : b;
      Detection d = det({0, 0}, kGreen);
      d.camera_xyz = T.inverse() * person + Eigen::Vector3d(n(rng), n(rng), 0);
      TrackerInput in = input(k, t + 0.01 * s, {d});
      in.world_from_camera = T;
      in.detections.sensor_id = s == 0 ? "a" : "b";
      for (TrackerInput& r : fuser.push(in)) frames.push_back(tracker.update(r));
    }
  }
  for (TrackerInput& r : fuser.flush()) frames.push_back(tracker.update(r));
  EXPECT_EQ(tracker.stats().tracks_created, 1u);
  EXPECT_EQ(tracker.stats().frames, 120u);
  const Track t = tracker.tracks().at(0);
  EXPECT_NEAR(t.world_xyz.x(), 2.0 + 0.3 * 59 / 30.0, 0.1);
  EXPECT_NEAR(t.world_xyz.y(), 0.5, 0.1);
  EXPECT_NEAR(t.velocity.x(), 0.3, 0.15);
}

}  // namespace
}  // namespace rgbd_people::track
