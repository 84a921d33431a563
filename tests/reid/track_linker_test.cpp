// TrackLinker on hand-made tracker outputs and hand-made signatures (no rendering).
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <vector>

#include "rgbd_people/reid/options.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/track_linker.h"

using namespace rgbd_people;
using namespace rgbd_people::reid;

namespace {

// A per-joint L2 signature (20 Kinect joints, 4 values each): every value is `person` plus a small
// per-frame wobble, so two people's signatures are ~2 * |a - b| * sqrt(80) / 2 apart.
Signature sig(double person, int frame) {
  Signature s;
  s.method = "sift";
  s.metric = Metric::L2;
  s.per_joint = true;
  s.set = JointSet::Kinect20;
  s.rows = cv::Mat(20, 4, CV_32F);
  for (int r = 0; r < 20; ++r)
    for (int c = 0; c < 4; ++c) s.rows.at<float>(r, c) = float(person + 0.01 * ((frame * 7 + r * 3 + c) % 5));
  s.valid.assign(20, 1);
  s.state.assign(20, JointState::Tracked);
  s.frame = frame;
  return s;
}

struct Obs {
  int id;          // tracker id
  double x, y;     // world position
  double person;   // signature value (< 0: no usable signature this frame)
  TrackState state = TrackState::Validated;
};

// One frame at 10 Hz; every observation is an associated, visible track with detection index k.
std::pair<TrackFrame, std::map<int, Signature>> frameOf(int k, const std::vector<Obs>& obs) {
  TrackFrame f;
  f.frame = k;
  f.stamp = 0.1 * k;
  std::map<int, Signature> sigs;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    Track t;
    t.id = obs[i].id;
    t.state = obs[i].state;
    t.world_xyz = {obs[i].x, obs[i].y, 0.9};
    t.visible = obs[i].state != TrackState::Occluded;
    t.detection = t.visible ? int(i) : -1;
    t.box = cv::Rect2d(100, 100, 50, 100);
    f.tracks.push_back(t);
    if (t.visible && obs[i].person >= 0) sigs[int(i)] = sig(obs[i].person, k);
  }
  return {f, sigs};
}

ReidTrackOptions opts() {
  ReidTrackOptions o;
  o.enabled = true;
  o.min_frames = 5;
  o.gallery_frames = 10;
  o.gallery_stride = 2;
  o.vote_fraction = 0.6;
  o.max_distance = 2.0;  // same person: <= 0.04 * sqrt(80) = 0.36; persons 1 apart: ~8.9
  o.max_speed = 2.5;
  o.max_lost_age = 60.0;
  o.hold_time = 1.0;
  return o;
}

// Ids reported per frame (tracks in Validated / Occluded state, as the MOT scoring sees them).
struct LinkRun {
  std::vector<TrackFrame> out;
  TrackLinkerStats stats;
};

LinkRun run(TrackLinker& linker, const std::vector<std::vector<Obs>>& frames) {
  LinkRun r;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    auto [f, s] = frameOf(int(k), frames[k]);
    r.out.push_back(linker.update(f, s));
  }
  r.stats = linker.stats();
  return r;
}

// The output id of the track reported (not New) at frame k nearest to x.
int reportedAt(const LinkRun& r, std::size_t k, double x) {
  int id = -2;
  double best = 1e9;
  for (const Track& t : r.out.at(k).tracks)
    if (t.state == TrackState::Validated || t.state == TrackState::Occluded)
      if (std::abs(t.world_xyz.x() - x) < best) {
        best = std::abs(t.world_xyz.x() - x);
        id = t.id;
      }
  return id;
}

// Person A (signature value 1) as track 1 for frames [0, 20), gone for 20 frames, back as track 2.
std::vector<std::vector<Obs>> reentry(double returning_person, double x_back = 1.0) {
  std::vector<std::vector<Obs>> frames;
  for (int k = 0; k < 20; ++k) frames.push_back({{1, 0.02 * k, 0.0, 1.0}});
  for (int k = 20; k < 40; ++k) frames.push_back({});
  for (int k = 40; k < 60; ++k) frames.push_back({{2, x_back, 0.0, returning_person}});
  return frames;
}

}  // namespace

TEST(TrackLinker, LostPersonReenteringGetsTheOldId) {
  TrackLinker linker(opts(), ReidOptions());
  const LinkRun r = run(linker, reentry(1.0));
  EXPECT_EQ(r.stats.relinked, 1u);
  EXPECT_EQ(linker.outputId(2), 1);
  // Held back (reported New) until decided at its 5th signature (frame 44), then id 1.
  for (std::size_t k = 40; k < 44; ++k) {
    ASSERT_EQ(r.out[k].tracks.size(), 1u);
    EXPECT_EQ(r.out[k].tracks[0].state, TrackState::New) << k;
  }
  for (std::size_t k = 44; k < 60; ++k) EXPECT_EQ(reportedAt(r, k, 1.0), 1) << k;
  EXPECT_EQ(r.stats.held_frames, 4u);
}

TEST(TrackLinker, DifferentPersonEnteringKeepsItsOwnId) {
  TrackLinker linker(opts(), ReidOptions());
  const LinkRun r = run(linker, reentry(3.0));
  EXPECT_EQ(r.stats.relinked, 0u);
  EXPECT_EQ(linker.outputId(2), 2);
  for (std::size_t k = 44; k < 60; ++k) EXPECT_EQ(reportedAt(r, k, 1.0), 2) << k;
}

TEST(TrackLinker, WithoutDistanceLimitTheOnlyCandidateWinsAllVotes) {
  // max_distance = 0 (no limit): a single candidate always gets every vote, so it is linked; the
  // distance limit is what keeps strangers out.
  ReidTrackOptions o = opts();
  o.max_distance = 0.0;
  TrackLinker linker(o, ReidOptions());
  run(linker, reentry(3.0));
  EXPECT_EQ(linker.outputId(2), 1);
}

TEST(TrackLinker, MaxSpeedRulesOutFarCandidates) {
  // Back after 2.1 s at 20 m from where it was lost: 2.5 m/s cannot cover it.
  ReidTrackOptions o = opts();
  TrackLinker linker(o, ReidOptions());
  const LinkRun r = run(linker, reentry(1.0, 20.0));
  EXPECT_EQ(r.stats.relinked, 0u);
  EXPECT_EQ(r.stats.no_candidate, 2u);  // track 1 at the start and track 2
  EXPECT_EQ(linker.outputId(2), 2);
  // Nothing held: no candidate.
  EXPECT_EQ(r.stats.held_frames, 0u);
}

TEST(TrackLinker, MaxLostAgeRulesOutOldCandidates) {
  ReidTrackOptions o = opts();
  o.max_lost_age = 1.0;  // lost at 1.9 s, back at 4.0 s
  TrackLinker linker(o, ReidOptions());
  const LinkRun r = run(linker, reentry(1.0));
  EXPECT_EQ(r.stats.relinked, 0u);
  EXPECT_EQ(linker.outputId(2), 2);
}

TEST(TrackLinker, TwoLostTwoReenteringAreResolved) {
  // A (1.0, track 1) and B (3.0, track 2) walk, leave; two new tracks come back side by side:
  // track 3 is B, track 4 is A.
  std::vector<std::vector<Obs>> frames;
  for (int k = 0; k < 20; ++k) frames.push_back({{1, 0.0, 0.0, 1.0}, {2, 0.5, 0.0, 3.0}});
  for (int k = 20; k < 40; ++k) frames.push_back({});
  for (int k = 40; k < 60; ++k) frames.push_back({{3, 0.0, 0.0, 3.0}, {4, 0.5, 0.0, 1.0}});
  TrackLinker linker(opts(), ReidOptions());
  const LinkRun r = run(linker, frames);
  EXPECT_EQ(r.stats.relinked, 2u);
  EXPECT_EQ(linker.outputId(3), 2);
  EXPECT_EQ(linker.outputId(4), 1);
}

TEST(TrackLinker, NoOutputIdUsedTwiceAtOnce) {
  // Two lost people that look alike (1.0 and 1.02) and three new tracks that all look like them:
  // at most one new track per lost id, and no frame reports an id twice.
  std::vector<std::vector<Obs>> frames;
  for (int k = 0; k < 20; ++k) frames.push_back({{1, 0.0, 0.0, 1.0}, {2, 0.5, 0.0, 1.02}});
  for (int k = 20; k < 40; ++k) frames.push_back({});
  for (int k = 40; k < 70; ++k) frames.push_back({{3, 0.0, 0.0, 1.0}, {4, 0.5, 0.0, 1.01}, {5, 1.0, 0.0, 1.0}});
  TrackLinker linker(opts(), ReidOptions());
  const LinkRun r = run(linker, frames);
  EXPECT_EQ(r.stats.relinked, 2u);
  for (const TrackFrame& f : r.out) {
    std::set<int> ids;
    for (const Track& t : f.tracks) EXPECT_TRUE(ids.insert(t.id).second) << "frame " << f.frame << " id " << t.id;
  }
  std::set<int> outs{linker.outputId(3), linker.outputId(4), linker.outputId(5)};
  EXPECT_EQ(outs.size(), 3u);
}

TEST(TrackLinker, KeptThroughOcclusionNothingChanges) {
  // The tracker keeps track 1 through an occlusion (Occluded, not visible): no new track, no decision.
  std::vector<std::vector<Obs>> frames;
  for (int k = 0; k < 20; ++k) frames.push_back({{1, 0.02 * k, 0.0, 1.0}});
  for (int k = 20; k < 30; ++k) frames.push_back({{1, 0.4, 0.0, 1.0, TrackState::Occluded}});
  for (int k = 30; k < 40; ++k) frames.push_back({{1, 0.4, 0.0, 1.0}});
  TrackLinker linker(opts(), ReidOptions());
  const LinkRun r = run(linker, frames);
  EXPECT_EQ(r.stats.relinked, 0u);
  for (std::size_t k = 0; k < 40; ++k) EXPECT_EQ(reportedAt(r, k, 0.4), 1);
}

TEST(TrackLinker, OccludedTrackFoundAgainElsewhereIsTakenOver) {
  // Track 1 goes occluded (the tracker keeps it) and the same person is picked up by a new track 2
  // 1 m away: track 2 takes id 1 and track 1 is no longer reported. Found at once 1 m away (0.1 s
  // later) would be out of max_speed's reach.
  std::vector<std::vector<Obs>> frames;
  for (int k = 0; k < 20; ++k) frames.push_back({{1, 0.0, 0.0, 1.0}});
  // Lost at 1.9 s, found at 2.5 s 1 m away (2.5 m/s x 0.6 s = 1.5 m: reachable).
  for (int k = 20; k < 25; ++k) frames.push_back({{1, 0.0, 0.0, 1.0, TrackState::Occluded}});
  for (int k = 25; k < 35; ++k) frames.push_back({{1, 0.0, 0.0, 1.0, TrackState::Occluded}, {2, 1.0, 0.0, 1.0}});
  TrackLinker linker(opts(), ReidOptions());
  const LinkRun r = run(linker, frames);
  EXPECT_EQ(r.stats.relinked, 1u);
  EXPECT_EQ(r.stats.from_occluded, 1u);
  EXPECT_EQ(linker.outputId(2), 1);
  ASSERT_EQ(r.out.back().tracks.size(), 1u);
  EXPECT_EQ(r.out.back().tracks[0].id, 1);
  EXPECT_NEAR(r.out.back().tracks[0].world_xyz.x(), 1.0, 1e-12);
}

TEST(TrackLinker, HoldTimeGivesUpWithoutSignatures) {
  // The new track never has a usable signature: held for hold_time (1 s = 10 frames), then
  // reported under its own id.
  auto frames = reentry(-1.0);
  TrackLinker linker(opts(), ReidOptions());
  const LinkRun r = run(linker, frames);
  EXPECT_EQ(r.stats.timed_out, 1u);
  EXPECT_EQ(r.stats.relinked, 0u);
  EXPECT_EQ(reportedAt(r, 49, 1.0), -2);  // still held at 0.9 s
  EXPECT_EQ(reportedAt(r, 51, 1.0), 2);
}

TEST(TrackLinker, Deterministic) {
  std::vector<std::vector<Obs>> frames;
  for (int k = 0; k < 20; ++k) frames.push_back({{1, 0.0, 0.0, 1.0}, {2, 0.5, 0.0, 1.01}});
  for (int k = 20; k < 40; ++k) frames.push_back({});
  for (int k = 40; k < 60; ++k) frames.push_back({{3, 0.0, 0.0, 1.005}, {4, 0.5, 0.0, 1.005}});
  TrackLinker a(opts(), ReidOptions()), b(opts(), ReidOptions());
  const LinkRun ra = run(a, frames), rb = run(b, frames);
  ASSERT_EQ(ra.out.size(), rb.out.size());
  for (std::size_t k = 0; k < ra.out.size(); ++k) {
    ASSERT_EQ(ra.out[k].tracks.size(), rb.out[k].tracks.size());
    for (std::size_t i = 0; i < ra.out[k].tracks.size(); ++i) {
      EXPECT_EQ(ra.out[k].tracks[i].id, rb.out[k].tracks[i].id);
      EXPECT_EQ(ra.out[k].tracks[i].state, rb.out[k].tracks[i].state);
    }
  }
  EXPECT_EQ(a.outputId(3), b.outputId(3));
  EXPECT_EQ(a.outputId(4), b.outputId(4));
}

TEST(TrackLinker, InvalidOptionsAndStampsThrow) {
  ReidTrackOptions o = opts();
  o.min_frames = 0;
  EXPECT_THROW(TrackLinker(o, ReidOptions()), Error);
  o = opts();
  o.hold_time = -1;
  EXPECT_THROW(TrackLinker(o, ReidOptions()), Error);
  TrackLinker linker(opts(), ReidOptions());
  TrackFrame f;
  f.stamp = std::nan("");
  EXPECT_THROW(linker.update(f, {}), Error);
}
