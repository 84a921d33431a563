// Re-identification inside tracking: new tracks are linked to recently lost ones by multi-frame
// voting over skeleton signatures (docs/tracking.md, "Re-identification in tracking").
#include "rgbd_people/reid/track_linker.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <set>
#include <string>
#include <utility>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/matching.h"

namespace rgbd_people::reid {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Output ids given to a taken-over track that comes back while its old id is in use elsewhere.
// Tracker ids stay far below this.
constexpr int kFreshIdBase = 1000000000;

}  // namespace

struct TrackLinker::Impl {
  ReidTrackOptions options;
  ReidOptions reid;
  TrackLinkerStats stats;

  // One tracker track as the linker sees it.
  struct Info {
    int output = -1;            // reported id
    bool decided = false;       // linked or finally kept its own id
    bool ever_validated = false;
    bool retired = false;       // its identity was taken over by a new track: not reported
    double first_stamp = 0;     // first frame (of this life: reset when a retired track comes back)
    Eigen::Vector2d first_xy{0, 0};
    bool has_visible = false;
    double last_visible_stamp = 0;
    Eigen::Vector2d last_visible_xy{0, 0};
    std::size_t usable = 0;     // usable signatures seen (gallery striding)
    std::deque<Signature> gallery;
    std::vector<Signature> probe;  // signatures collected while undecided
  };
  std::map<int, Info> tracks;  // by tracker id

  // An identity no live track reports any more.
  struct Lost {
    double stamp = 0;            // last time it was seen (associated)
    Eigen::Vector2d xy{0, 0};
    std::deque<Signature> gallery;
  };
  std::map<int, Lost> lost;    // by output id
  int next_fresh = kFreshIdBase;

  void addToGallery(Info& t, const Signature& s) {
    if (t.usable % std::size_t(options.gallery_stride) == 0) {
      t.gallery.push_back(s);
      while (t.gallery.size() > std::size_t(options.gallery_frames)) t.gallery.pop_front();
    }
    ++t.usable;
  }

  // A candidate identity for an undecided track.
  struct Candidate {
    int output = -1;
    int tracker_id = -1;  // >= 0: a live occluded track that would be taken over; -1: lost
    const std::deque<Signature>* gallery = nullptr;
  };

  bool reachable(const Info& n, double stamp, const Eigen::Vector2d& xy) const {
    const double dt = n.first_stamp - stamp;
    if (!(dt > 0)) return false;  // seen at the same time as the new track: another person
    return (n.first_xy - xy).norm() <= options.max_speed * dt;
  }

  // Candidates of the undecided track `id` at `now`, in increasing output id (determinism).
  std::vector<Candidate> candidates(int id, const Info& n, double now, const std::set<int>& taken,
                                    const std::set<int>& live_outputs) const {
    std::vector<Candidate> out;
    for (const auto& [oid, l] : lost) {
      if (taken.count(oid) || live_outputs.count(oid)) continue;
      if (now - l.stamp > options.max_lost_age || l.gallery.empty()) continue;
      if (!reachable(n, l.stamp, l.xy)) continue;
      out.push_back({oid, -1, &l.gallery});
    }
    // Live tracks the tracker still keeps as occluded: the new track may be the same person found
    // again away from the prediction (the tracker deletes the old one only after occluded_timeout).
    for (const auto& [tid, t] : tracks) {
      if (tid == id || !t.decided || t.retired || !t.ever_validated || !t.has_visible || t.gallery.empty()) continue;
      if (taken.count(t.output)) continue;
      if (now - t.last_visible_stamp > options.max_lost_age) continue;
      if (!reachable(n, t.last_visible_stamp, t.last_visible_xy)) continue;
      out.push_back({t.output, tid, &t.gallery});
    }
    std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.output < b.output; });
    return out;
  }

  struct Vote {
    std::size_t best = 0;     // index into the candidates
    std::size_t votes = 0;
    double mean = kInf;
    bool accepted = false;
  };

  Vote vote(const std::vector<Signature>& probe, const std::vector<Candidate>& cands) const {
    Vote v;
    if (cands.empty() || probe.empty()) return v;
    std::vector<std::size_t> votes(cands.size(), 0);
    std::vector<double> sum(cands.size(), 0.0);
    std::vector<std::size_t> finite(cands.size(), 0);
    for (const Signature& s : probe) {
      double best = kInf;
      std::size_t arg = cands.size();
      for (std::size_t c = 0; c < cands.size(); ++c) {
        double d = kInf;
        for (const Signature& g : *cands[c].gallery) d = std::min(d, signatureDistance(s, g, reid));
        if (std::isfinite(d)) {
          sum[c] += d;
          ++finite[c];
        }
        if (d < best) {  // strict: ties go to the lower output id
          best = d;
          arg = c;
        }
      }
      if (arg < cands.size()) ++votes[arg];
    }
    for (std::size_t c = 0; c < cands.size(); ++c) {
      const double mean = finite[c] ? sum[c] / double(finite[c]) : kInf;
      const bool better = votes[c] > v.votes || (votes[c] == v.votes && votes[c] > 0 && mean < v.mean);
      if (better) {
        v.best = c;
        v.votes = votes[c];
        v.mean = mean;
      }
    }
    v.accepted = v.votes > 0 && double(v.votes) >= options.vote_fraction * double(probe.size()) - 1e-9 &&
                 std::isfinite(v.mean) && (options.max_distance <= 0 || v.mean < options.max_distance);
    return v;
  }
};

TrackLinker::TrackLinker(const ReidTrackOptions& options, const ReidOptions& reid) : impl_(std::make_unique<Impl>()) {
  options.validate();
  reid.validate();
  impl_->options = options;
  impl_->reid = reid;
}
TrackLinker::~TrackLinker() = default;
TrackLinker::TrackLinker(TrackLinker&&) noexcept = default;
TrackLinker& TrackLinker::operator=(TrackLinker&&) noexcept = default;

int TrackLinker::outputId(int track_id) const {
  const auto it = impl_->tracks.find(track_id);
  return it == impl_->tracks.end() ? track_id : it->second.output;
}

const TrackLinkerStats& TrackLinker::stats() const { return impl_->stats; }

TrackFrame TrackLinker::update(const TrackFrame& frame, const std::map<int, Signature>& signatures) {
  Impl& m = *impl_;
  const ReidTrackOptions& o = m.options;
  const double now = frame.stamp;
  if (!std::isfinite(now)) throw Error("track linker", "frame " + std::to_string(frame.frame) + ": non-finite stamp");

  // 1. Bookkeeping: new tracks, positions, signatures, tracks that ended.
  std::set<int> present;
  for (const Track& t : frame.tracks) {
    if (t.state == TrackState::Deleted) continue;
    present.insert(t.id);
    auto [it, created] = m.tracks.try_emplace(t.id);
    Impl::Info& info = it->second;
    if (created) {
      info.output = t.id;
      info.first_stamp = now;
      info.first_xy = t.world_xyz.head<2>();
    }
    if (info.retired && t.visible && t.detection >= 0) {
      // Taken over while occluded, found again: a new life under a fresh id, decided again.
      info = Impl::Info();
      info.output = m.next_fresh++;
      info.first_stamp = now;
      info.first_xy = t.world_xyz.head<2>();
    }
    if (t.state == TrackState::Validated) info.ever_validated = true;
    if (t.visible && t.detection >= 0) {
      info.has_visible = true;
      info.last_visible_stamp = now;
      info.last_visible_xy = t.world_xyz.head<2>();
      const auto s = signatures.find(t.detection);
      if (s != signatures.end() && !info.retired) {
        m.addToGallery(info, s->second);
        if (!info.decided && info.probe.size() < std::size_t(o.min_frames)) info.probe.push_back(s->second);
      }
    }
  }
  // Tracks deleted now or gone from the frame become lost identities.
  std::map<int, int> ended;  // tracker id -> output id (-1: retired, not reported) of tracks ended now
  for (auto it = m.tracks.begin(); it != m.tracks.end();) {
    if (present.count(it->first)) {
      ++it;
      continue;
    }
    Impl::Info& info = it->second;
    ended[it->first] = info.retired ? -1 : info.output;
    if (!info.retired && info.ever_validated && info.has_visible && !info.gallery.empty()) {
      Impl::Lost& l = m.lost[info.output];
      l.stamp = info.last_visible_stamp;
      l.xy = info.last_visible_xy;
      l.gallery = std::move(info.gallery);
    }
    it = m.tracks.erase(it);
  }
  for (auto it = m.lost.begin(); it != m.lost.end();) {
    if (now - it->second.stamp > o.max_lost_age) it = m.lost.erase(it);
    else ++it;
  }

  // 2. Decisions. Tracks with min_frames signatures vote; several deciding at once are linked in
  // order of increasing mean distance, each candidate to one track.
  std::set<int> live_outputs;  // ids reported by decided, not retired tracks
  for (const auto& [id, t] : m.tracks)
    if (t.decided && !t.retired) live_outputs.insert(t.output);
  // A track the tracker reports now (validated or occluded) whose hold time is over decides with
  // the signatures it has, however few: its id is about to be reported and never changes after.
  std::set<int> reported_now;
  for (const Track& tr : frame.tracks)
    if (tr.state != TrackState::New && tr.state != TrackState::Deleted) reported_now.insert(tr.id);
  std::vector<int> deciding;
  for (auto& [id, t] : m.tracks) {
    if (t.decided || t.retired || t.probe.empty()) continue;
    const bool due = reported_now.count(id) && now - t.first_stamp >= o.hold_time - 1e-9;
    if (t.probe.size() >= std::size_t(o.min_frames) || due) deciding.push_back(id);
  }
  std::set<int> taken;
  while (!deciding.empty()) {
    int best_track = -1;
    Impl::Vote best_vote;
    Impl::Candidate best_cand;
    for (int id : deciding) {
      const Impl::Info& t = m.tracks.at(id);
      const std::vector<Impl::Candidate> c = m.candidates(id, t, now, taken, live_outputs);
      const Impl::Vote v = m.vote(t.probe, c);
      if (v.accepted && (best_track < 0 || v.mean < best_vote.mean)) {
        best_track = id;
        best_vote = v;
        best_cand = c[v.best];
      }
    }
    if (best_track < 0) {  // nobody links: all decided as themselves
      for (int id : deciding) {
        Impl::Info& t = m.tracks.at(id);
        const bool had = !m.candidates(id, t, now, taken, live_outputs).empty();
        t.decided = true;
        t.probe.clear();
        ++m.stats.decided;
        if (!had) ++m.stats.no_candidate;
        live_outputs.insert(t.output);
      }
      break;
    }
    Impl::Info& t = m.tracks.at(best_track);
    std::deque<Signature> gallery;
    if (best_cand.tracker_id >= 0) {
      Impl::Info& old = m.tracks.at(best_cand.tracker_id);
      old.retired = true;
      gallery = std::move(old.gallery);
      old.gallery.clear();
      ++m.stats.from_occluded;
    } else {
      gallery = std::move(m.lost.at(best_cand.output).gallery);
      m.lost.erase(best_cand.output);
    }
    for (const Signature& s : t.gallery) gallery.push_back(s);
    while (gallery.size() > std::size_t(o.gallery_frames)) gallery.pop_front();
    t.gallery = std::move(gallery);
    t.output = best_cand.output;
    t.decided = true;
    t.probe.clear();
    ++m.stats.decided;
    ++m.stats.relinked;
    taken.insert(best_cand.output);
    live_outputs.insert(best_cand.output);
    deciding.erase(std::find(deciding.begin(), deciding.end(), best_track));
  }

  // 3. Undecided tracks: held back while a candidate exists (hold_time), else decided as themselves
  // once the tracker reports them.
  std::set<int> held;
  for (const Track& tr : frame.tracks) {
    if (tr.state == TrackState::Deleted) continue;
    Impl::Info& t = m.tracks.at(tr.id);
    if (t.decided || t.retired) continue;
    const bool has_cand = !m.candidates(tr.id, t, now, taken, live_outputs).empty();
    if (has_cand && now - t.first_stamp <= o.hold_time + 1e-9) {
      held.insert(tr.id);
      continue;
    }
    if (tr.state == TrackState::New) continue;  // not reported anyway: keep collecting
    t.decided = true;
    t.probe.clear();
    ++m.stats.decided;
    if (has_cand) ++m.stats.timed_out;
    else ++m.stats.no_candidate;
    live_outputs.insert(t.output);
  }

  // 4. Output.
  TrackFrame out;
  out.frame = frame.frame;
  out.stamp = frame.stamp;
  out.tracks.reserve(frame.tracks.size());
  for (const Track& tr : frame.tracks) {
    Track t = tr;
    const auto it = m.tracks.find(tr.id);
    if (it != m.tracks.end()) {
      if (it->second.retired) continue;
      t.id = it->second.output;
      if (held.count(tr.id) && t.state != TrackState::New) {
        t.state = TrackState::New;
        ++m.stats.held_frames;
      }
    } else if (const auto e = ended.find(tr.id); e != ended.end()) {  // deleted now
      if (e->second < 0) continue;
      t.id = e->second;
    }
    out.tracks.push_back(std::move(t));
  }
  return out;
}

}  // namespace rgbd_people::reid
