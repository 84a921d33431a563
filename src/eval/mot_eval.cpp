// Multi-object tracking evaluation with py-motmetrics' definitions (docs/evaluation.md, "Tracking metrics").
#include "rgbd_people/eval/mot_eval.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include "rgbd_people/core/assignment.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

bool allowed(double d) { return std::isfinite(d); }

// Ratios as py-motmetrics computes them with numpy: 0/0 = NaN, x/0 = inf.
double ratio(double num, double den) { return num / den; }

void fillRatios(MotMetrics& m) {
  const double objects = double(m.objects), det = double(m.detections);
  m.mota = 1.0 - ratio(double(m.fn + m.idsw + m.fp), objects);
  m.motp = ratio(m.distance_sum, det);
  m.motp_iou = m.iou_distances ? 1.0 - m.motp : kNaN;
  m.precision = ratio(det, double(m.fp) + det);
  m.recall = ratio(det, objects);
  m.idp = ratio(double(m.idtp), double(m.idtp + m.idfp));
  m.idr = ratio(double(m.idtp), double(m.idtp + m.idfn));
  m.idf1 = ratio(2.0 * double(m.idtp), double(m.objects + m.predictions));
}

}  // namespace

const char* toString(MotEventType type) {
  switch (type) {
    case MotEventType::Match: return "MATCH";
    case MotEventType::Switch: return "SWITCH";
    case MotEventType::Miss: return "MISS";
    case MotEventType::FalsePositive: return "FP";
  }
  return "?";
}

const char* toString(MotMode mode) { return mode == MotMode::Box2D ? "2d" : "3d"; }

// ---- accumulator ----------------------------------------------------------------------------------

MotAccumulator::MotAccumulator(int reentry_frames, Carryover carryover)
    : reentry_frames_(reentry_frames), carryover_(carryover) {
  require(reentry_frames >= 1, "mot accumulator", "reentry_frames must be >= 1, got " + std::to_string(reentry_frames));
}

void MotAccumulator::update(const std::vector<int>& objects, const std::vector<int>& hypotheses,
                            const Eigen::MatrixXd& distances, std::int64_t frame) {
  const std::string src = "mot accumulator";
  const std::string where = "frame " + std::to_string(frame);
  if (have_frame_ && frame <= last_frame_)
    throw Error(src, where + " does not follow frame " + std::to_string(last_frame_) + " (frames must increase)");
  const Eigen::Index no = Eigen::Index(objects.size()), nh = Eigen::Index(hypotheses.size());
  const bool empty_ok = (no == 0 || nh == 0) && distances.size() == 0;
  if (!empty_ok && (distances.rows() != no || distances.cols() != nh))
    throw Error(src, where + ": distance matrix is " + std::to_string(distances.rows()) + " x " +
                         std::to_string(distances.cols()) + ", expected " + std::to_string(no) + " x " +
                         std::to_string(nh));
  {
    std::set<int> seen;
    for (int o : objects)
      if (!seen.insert(o).second) throw Error(src, where + ": object id " + std::to_string(o) + " appears twice");
    seen.clear();
    for (int h : hypotheses)
      if (!seen.insert(h).second) throw Error(src, where + ": hypothesis id " + std::to_string(h) + " appears twice");
  }
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(no, nh, kNaN);
  if (no > 0 && nh > 0) {
    for (Eigen::Index i = 0; i < no; ++i)
      for (Eigen::Index j = 0; j < nh; ++j) {
        const double x = distances(i, j);
        if (std::isnan(x) || x == std::numeric_limits<double>::infinity()) continue;
        if (!std::isfinite(x))
          throw Error(src, where + ": distance (" + std::to_string(i) + ", " + std::to_string(j) + ") is " + number(x));
        d(i, j) = x;
      }
  }

  // Raw presence counts (the identity metrics).
  for (int o : objects) ++object_frames_[o];
  for (int h : hypotheses) ++hypothesis_frames_[h];
  for (Eigen::Index i = 0; i < no; ++i)
    for (Eigen::Index j = 0; j < nh; ++j)
      if (allowed(d(i, j))) ++pair_frames_[{objects[std::size_t(i)], hypotheses[std::size_t(j)]}];

  std::vector<char> o_done(std::size_t(no), 0), h_done(std::size_t(nh), 0);
  auto match = [&](Eigen::Index i, Eigen::Index j, MotEventType type) {
    const int o = objects[std::size_t(i)], h = hypotheses[std::size_t(j)];
    MotEvent e;
    e.frame = frame;
    e.type = type;
    e.object = o;
    e.hypothesis = h;
    e.distance = d(i, j);
    if (type == MotEventType::Switch) {
      const auto seen = last_seen_.find(o);
      e.reentry = seen != last_seen_.end() && frame - seen->second - 1 >= std::int64_t(reentry_frames_);
    }
    events_.push_back(e);
    o_done[std::size_t(i)] = h_done[std::size_t(j)] = 1;
    last_hypothesis_[o] = h;
    last_match_frame_[o] = frame;
  };

  if (no > 0 && nh > 0) {
    // 1. Carry over the established correspondences.
    for (Eigen::Index i = 0; i < no; ++i) {
      const int o = objects[std::size_t(i)];
      const auto prev = last_hypothesis_.find(o);
      if (prev == last_hypothesis_.end()) continue;
      if (carryover_ == Carryover::PreviousUpdate && !(have_frame_ && last_match_frame_[o] == last_frame_)) continue;
      for (Eigen::Index j = 0; j < nh; ++j) {
        if (h_done[std::size_t(j)] || hypotheses[std::size_t(j)] != prev->second) continue;
        if (allowed(d(i, j))) match(i, j, MotEventType::Match);
        break;
      }
    }
    // 2. Assign the rest.
    Eigen::MatrixXd rest = d;
    for (Eigen::Index i = 0; i < no; ++i)
      if (o_done[std::size_t(i)]) rest.row(i).setConstant(kNaN);
    for (Eigen::Index j = 0; j < nh; ++j)
      if (h_done[std::size_t(j)]) rest.col(j).setConstant(kNaN);
    const std::vector<int> row_to_col = solveAssignment(rest);
    for (Eigen::Index i = 0; i < no; ++i) {
      const int j = row_to_col[std::size_t(i)];
      if (j < 0 || !allowed(rest(i, j))) continue;
      const int o = objects[std::size_t(i)];
      const auto prev = last_hypothesis_.find(o);
      const bool is_switch = prev != last_hypothesis_.end() && prev->second != hypotheses[std::size_t(j)];
      match(i, j, is_switch ? MotEventType::Switch : MotEventType::Match);
    }
  }
  // 3. Misses, 4. false positives.
  for (Eigen::Index i = 0; i < no; ++i)
    if (!o_done[std::size_t(i)]) {
      MotEvent e;
      e.frame = frame;
      e.type = MotEventType::Miss;
      e.object = objects[std::size_t(i)];
      events_.push_back(e);
    }
  for (Eigen::Index j = 0; j < nh; ++j)
    if (!h_done[std::size_t(j)]) {
      MotEvent e;
      e.frame = frame;
      e.type = MotEventType::FalsePositive;
      e.hypothesis = hypotheses[std::size_t(j)];
      events_.push_back(e);
    }
  for (int o : objects) last_seen_[o] = frame;
  have_frame_ = true;
  last_frame_ = frame;
  ++frames_;
}

// ---- metrics --------------------------------------------------------------------------------------

const char* toString(TrackedRatioRule rule) { return rule == TrackedRatioRule::Devkit ? "devkit" : "motmetrics"; }

MotMetrics computeMetrics(const MotAccumulator& acc, TrackedRatioRule rule) {
  MotMetrics m;
  m.frames = acc.frameCount();
  m.iou_distances = acc.iouDistances();
  struct ObjectHistory {
    std::size_t present = 0, tracked = 0, frag = 0;
    bool started = false, in_miss = false;
    std::size_t pending_miss_runs = 0;  // miss runs after the last tracked frame (not counted yet)
  };
  std::map<int, ObjectHistory> hist;
  for (const MotEvent& e : acc.events()) {
    switch (e.type) {
      case MotEventType::Match: ++m.matches; break;
      case MotEventType::Switch:
        ++m.idsw;
        ++(e.reentry ? m.idsw_reentry : m.idsw_swap);
        break;
      case MotEventType::Miss: ++m.fn; break;
      case MotEventType::FalsePositive: ++m.fp; break;
    }
    if (e.type == MotEventType::Match || e.type == MotEventType::Switch) m.distance_sum += e.distance;
    if (e.type == MotEventType::FalsePositive) continue;
    ObjectHistory& h = hist[e.object];
    ++h.present;
    if (e.type == MotEventType::Miss) {
      // A tracked -> missed transition inside the span between the first and the last tracked frame.
      if (h.started && !h.in_miss) ++h.pending_miss_runs;
      h.in_miss = true;
    } else {
      ++h.tracked;
      h.started = true;
      h.in_miss = false;
      h.frag += h.pending_miss_runs;
      h.pending_miss_runs = 0;
    }
  }
  m.detections = m.matches + m.idsw;
  m.objects = m.matches + m.idsw + m.fn;
  m.predictions = m.matches + m.idsw + m.fp;
  m.unique_objects = hist.size();
  for (const auto& [id, h] : hist) {
    (void)id;
    const double r = double(h.tracked) / double(h.present);
    if (rule == TrackedRatioRule::Devkit ? r > 0.8 : r >= 0.8)
      ++m.mt;
    else if (r >= 0.2)
      ++m.pt;
    else
      ++m.ml;
    m.frag += h.frag;
  }

  // Identity metrics: the bipartite matching of object and hypothesis trajectories that maximizes the
  // frames they share within the threshold. py-motmetrics solves it on an (no + nh) square matrix of
  // fp + fn costs with dummy rows/columns; its minimum cost is objects + predictions - 2 * max(shared),
  // so the same optimum is found on the no x nh matrix of -shared (every pair allowed: any matching
  // extends to a maximum-cardinality one without losing shared frames).
  const auto& of = acc.objectFrames();
  const auto& hf = acc.hypothesisFrames();
  std::map<int, Eigen::Index> oidx, hidx;
  for (const auto& [o, n] : of) {
    (void)n;
    oidx.emplace(o, Eigen::Index(oidx.size()));
  }
  for (const auto& [h, n] : hf) {
    (void)n;
    hidx.emplace(h, Eigen::Index(hidx.size()));
  }
  std::size_t shared = 0;
  if (!oidx.empty() && !hidx.empty() && !acc.pairFrames().empty()) {
    Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(Eigen::Index(oidx.size()), Eigen::Index(hidx.size()));
    for (const auto& [pair, n] : acc.pairFrames()) cost(oidx.at(pair.first), hidx.at(pair.second)) = -double(n);
    const std::vector<int> r2c = solveAssignment(cost);
    for (std::size_t r = 0; r < r2c.size(); ++r)
      if (r2c[r] >= 0) shared += std::size_t(-cost(Eigen::Index(r), r2c[r]));
  }
  std::size_t object_instances = 0, hypothesis_instances = 0;
  for (const auto& [o, n] : of) {
    (void)o;
    object_instances += n;
  }
  for (const auto& [h, n] : hf) {
    (void)h;
    hypothesis_instances += n;
  }
  m.idfn = object_instances - shared;
  m.idfp = hypothesis_instances - shared;
  m.idtp = m.objects - m.idfn;  // py-motmetrics: num_objects - idfn (= shared)
  fillRatios(m);
  return m;
}

MotMetrics overallMetrics(const std::vector<MotMetrics>& seqs) {
  MotMetrics m;
  m.iou_distances = !seqs.empty();
  for (const MotMetrics& s : seqs) {
    m.frames += s.frames;
    m.objects += s.objects;
    m.predictions += s.predictions;
    m.matches += s.matches;
    m.fp += s.fp;
    m.fn += s.fn;
    m.idsw += s.idsw;
    m.idsw_swap += s.idsw_swap;
    m.idsw_reentry += s.idsw_reentry;
    m.detections += s.detections;
    m.unique_objects += s.unique_objects;
    m.mt += s.mt;
    m.pt += s.pt;
    m.ml += s.ml;
    m.frag += s.frag;
    m.idtp += s.idtp;
    m.idfp += s.idfp;
    m.idfn += s.idfn;
    m.distance_sum += s.distance_sum;
    m.iou_distances = m.iou_distances && s.iou_distances;
  }
  fillRatios(m);
  return m;
}

MotMetrics overallMetrics(const std::vector<const MotAccumulator*>& seqs, TrackedRatioRule rule) {
  std::vector<MotMetrics> per;
  per.reserve(seqs.size());
  for (const MotAccumulator* a : seqs) {
    require(a != nullptr, "mot metrics", "null accumulator");
    per.push_back(computeMetrics(*a, rule));
  }
  return overallMetrics(per);
}

// ---- distances and frames ------------------------------------------------------------------------

void MotOptions::validate() const {
  const std::string src = "mot options";
  require(std::isfinite(min_iou) && min_iou > 0 && min_iou <= 1, src, "min_iou must be in (0, 1], got " + number(min_iou));
  require(std::isfinite(max_distance) && max_distance > 0, src,
          "max_distance must be a positive number of metres, got " + number(max_distance));
  require(reentry_frames >= 1, src, "reentry_frames must be >= 1, got " + std::to_string(reentry_frames));
}

Eigen::MatrixXd motDistances(const std::vector<MotObject>& truth, const std::vector<MotObject>& hyps,
                             const MotOptions& options, std::int64_t frame, const std::string& source) {
  const Eigen::Index no = Eigen::Index(truth.size()), nh = Eigen::Index(hyps.size());
  const std::string where = "frame " + std::to_string(frame);
  auto check = [&](const MotObject& x, const char* what) {
    if (options.mode == MotMode::Box2D) {
      const cv::Rect2d& b = x.box;
      if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.width) || !std::isfinite(b.height))
        throw Error(source, where + ", " + what + " " + std::to_string(x.id) + ": non-finite box");
      if (b.width < 0 || b.height < 0)
        throw Error(source, where + ", " + what + " " + std::to_string(x.id) + ": negative box size");
    } else if (!x.ground.allFinite()) {
      throw Error(source, where + ", " + what + " " + std::to_string(x.id) + ": no (finite) ground-plane position");
    }
  };
  for (const MotObject& t : truth) check(t, "truth");
  for (const MotObject& h : hyps) check(h, "hypothesis");
  Eigen::MatrixXd d(no, nh);
  // py-motmetrics' iou_matrix(max_iou = 1 - min_iou): distance 1 - IoU, NaN above the threshold or for
  // an empty union.
  const double max_iou_distance = 1.0 - options.min_iou;
  for (Eigen::Index i = 0; i < no; ++i)
    for (Eigen::Index j = 0; j < nh; ++j) {
      const MotObject& a = truth[std::size_t(i)];
      const MotObject& b = hyps[std::size_t(j)];
      double v;
      if (options.mode == MotMode::Box2D) {
        const double ix = std::max(std::min(a.box.x + a.box.width, b.box.x + b.box.width) - std::max(a.box.x, b.box.x), 0.0);
        const double iy =
            std::max(std::min(a.box.y + a.box.height, b.box.y + b.box.height) - std::max(a.box.y, b.box.y), 0.0);
        const double inter = ix * iy;
        const double uni = a.box.width * a.box.height + b.box.width * b.box.height - inter;
        v = uni != 0 ? 1.0 - inter / uni : kNaN;
        if (v > max_iou_distance) v = kNaN;
      } else {
        v = (a.ground - b.ground).norm();
        if (v > options.max_distance) v = kNaN;
      }
      d(i, j) = v;
    }
  return d;
}

MotFrame withoutDontCare(const MotFrame& f, const MotOptions& options, const std::string& source) {
  const bool any_dont_care = std::any_of(f.truth.begin(), f.truth.end(), [](const MotObject& t) { return t.dont_care; });
  if (!any_dont_care) return f;
  const Eigen::MatrixXd all = motDistances(f.truth, f.hypotheses, options, f.frame, source);
  std::vector<char> drop(f.hypotheses.size(), 0);
  if (!f.hypotheses.empty()) {
    const std::vector<int> r2c = solveAssignment(all);
    for (std::size_t i = 0; i < f.truth.size(); ++i)
      if (f.truth[i].dont_care && r2c[i] >= 0 && std::isfinite(all(Eigen::Index(i), r2c[i]))) drop[std::size_t(r2c[i])] = 1;
  }
  MotFrame out;
  out.frame = f.frame;
  for (const MotObject& t : f.truth)
    if (!t.dont_care) out.truth.push_back(t);
  for (std::size_t j = 0; j < f.hypotheses.size(); ++j)
    if (!drop[j]) out.hypotheses.push_back(f.hypotheses[j]);
  return out;
}

MotAccumulator accumulate(const std::vector<MotFrame>& frames, const MotOptions& options, const std::string& source) {
  options.validate();
  MotAccumulator acc(options.reentry_frames);
  acc.setIouDistances(options.mode == MotMode::Box2D);
  bool first = true;
  std::int64_t last = 0;
  for (const MotFrame& f : frames) {
    if (!first && f.frame <= last)
      throw Error(source, "frame " + std::to_string(f.frame) + " does not follow frame " + std::to_string(last) +
                              " (frames must increase)");
    first = false;
    last = f.frame;
    const MotFrame kept = withoutDontCare(f, options, source);
    std::vector<int> oids, hids;
    for (const MotObject& t : kept.truth) oids.push_back(t.id);
    for (const MotObject& h : kept.hypotheses) hids.push_back(h.id);
    const Eigen::MatrixXd d = motDistances(kept.truth, kept.hypotheses, options, f.frame, source);
    try {
      acc.update(oids, hids, d, f.frame);
    } catch (const Error& e) {
      throw Error(source, e.problem());
    }
  }
  return acc;
}

// ---- MOTChallenge rows -----------------------------------------------------------------------------

std::vector<MotFrame> motFramesFromRows(const std::vector<MotRow>& gt, const std::vector<MotRow>& pred,
                                        bool devkit_preprocess) {
  auto object = [](const MotRow& r) {
    MotObject o;
    o.id = r.id;
    o.box = cv::Rect2d(r.box.x - 1.0, r.box.y - 1.0, r.box.width, r.box.height);
    if (!r.ground_truth) o.ground = Eigen::Vector2d(r.xyz.x(), r.xyz.y());
    return o;
  };
  std::map<std::int64_t, MotFrame> by_frame;
  std::map<std::int64_t, std::vector<const MotRow*>> gt_rows;
  for (const MotRow& r : gt) {
    if (devkit_preprocess && !r.ground_truth)
      throw Error("mot gt", "--devkit-preprocess needs 9-column MOT16/17 ground truth (consider, class, visibility); "
                            "frame " + std::to_string(r.frame) + " id " + std::to_string(r.id) + " has 10 columns");
    gt_rows[r.frameIndex()].push_back(&r);
  }
  for (const MotRow& r : pred) by_frame[r.frameIndex()].hypotheses.push_back(object(r));
  for (auto& [f, rows] : gt_rows) {
    MotFrame& frame = by_frame[f];
    if (!devkit_preprocess) {
      for (const MotRow* r : rows) frame.truth.push_back(object(*r));
      continue;
    }
    // The devkit: predictions assigned to distractors are dropped, then only considered pedestrians stay.
    if (!frame.hypotheses.empty()) {
      std::vector<MotObject> all;
      for (const MotRow* r : rows) all.push_back(object(*r));
      MotOptions o;
      o.min_iou = 0.5;
      const Eigen::MatrixXd d = motDistances(all, frame.hypotheses, o, f, "mot");
      const std::vector<int> r2c = solveAssignment(d);
      std::vector<char> drop(frame.hypotheses.size(), 0);
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const int c = rows[i]->object_class;
        const bool distractor = c == 2 || c == 7 || c == 8 || c == 12 || rows[i]->visibility < 0;
        if (distractor && r2c[i] >= 0 && std::isfinite(d(Eigen::Index(i), r2c[i]))) drop[std::size_t(r2c[i])] = 1;
      }
      std::vector<MotObject> kept;
      for (std::size_t j = 0; j < frame.hypotheses.size(); ++j)
        if (!drop[j]) kept.push_back(frame.hypotheses[j]);
      frame.hypotheses = std::move(kept);
    }
    for (const MotRow* r : rows)
      if (r->object_class == 1 && r->confidence >= 0.99) frame.truth.push_back(object(*r));
  }
  std::vector<MotFrame> out;
  out.reserve(by_frame.size());
  for (auto& [f, frame] : by_frame) {
    frame.frame = f;
    // py-motmetrics takes the union of the frames of the filtered gt and the preprocessed predictions:
    // with the devkit, a frame left with nothing is not a frame.
    if (devkit_preprocess && frame.truth.empty() && frame.hypotheses.empty()) continue;
    out.push_back(std::move(frame));
  }
  return out;
}

namespace {

/// Truth frames (don't care below min_visible) joined with hypotheses per frame index; hypotheses of a
/// frame without truth are an Error naming `what`.
std::vector<MotFrame> joinWithTruth(const std::vector<FrameTruth>& truth,
                                    const std::map<std::int64_t, std::vector<MotObject>>& hypotheses,
                                    double min_visible, const std::string& what) {
  require(std::isfinite(min_visible) && min_visible >= 0 && min_visible <= 1, "mot frames",
          "min_visible must be in [0, 1], got " + number(min_visible));
  std::map<std::int64_t, const FrameTruth*> by_index;
  for (const FrameTruth& t : truth) {
    if (t.index < 0) throw Error("ground truth", "negative frame index " + std::to_string(t.index));
    if (!by_index.emplace(t.index, &t).second)
      throw Error("ground truth", "frame " + std::to_string(t.index) + " appears twice");
  }
  for (const auto& [index, h] : hypotheses)
    if (!by_index.count(index)) throw Error(what, "frame " + std::to_string(index) + " has no ground truth");
  std::vector<MotFrame> out;
  for (const auto& [index, t] : by_index) {
    MotFrame mf;
    mf.frame = index;
    for (const PersonTruth& p : t->persons) {
      MotObject o;
      o.id = p.id;
      o.box = p.box;
      o.ground = p.centroid_world.head<2>();
      if (!std::isfinite(p.visible_fraction))
        throw Error("ground truth", "frame " + std::to_string(index) + ", person " + std::to_string(p.id) +
                                        ": non-finite visible_fraction");
      o.dont_care = p.visible_fraction < min_visible;
      mf.truth.push_back(o);
    }
    const auto it = hypotheses.find(index);
    if (it != hypotheses.end()) mf.hypotheses = it->second;
    out.push_back(std::move(mf));
  }
  return out;
}

}  // namespace

std::vector<MotFrame> motFramesFromTracks(const std::vector<TrackFrame>& tracks, const std::vector<FrameTruth>& truth,
                                          double min_visible) {
  std::map<std::int64_t, std::vector<MotObject>> hyps;
  for (const TrackFrame& f : tracks) {
    if (hyps.count(f.frame)) throw Error("tracks", "frame " + std::to_string(f.frame) + " appears twice");
    std::vector<MotObject>& h = hyps[f.frame];
    for (const Track& tr : f.tracks) {
      if (tr.state != TrackState::Validated && tr.state != TrackState::Occluded) continue;
      if (!(tr.box.width > 0 && tr.box.height > 0)) continue;
      MotObject o;
      o.id = tr.id;
      o.box = tr.box;
      o.ground = tr.world_xyz.head<2>();
      h.push_back(o);
    }
  }
  return joinWithTruth(truth, hyps, min_visible, "tracks");
}

std::vector<MotFrame> motFramesFromTruth(const std::vector<FrameTruth>& truth, const std::vector<MotRow>& pred,
                                         double min_visible, const std::string& pred_source) {
  std::map<std::int64_t, std::vector<MotObject>> hyps;
  for (const MotRow& r : pred) {
    if (r.ground_truth)
      throw Error(pred_source, "frame " + std::to_string(r.frame) + ": a 9-column ground-truth row, expected tracker output");
    MotObject o;
    o.id = r.id;
    o.box = r.box;
    o.ground = r.xyz.head<2>();
    hyps[r.frameIndex()].push_back(o);
  }
  return joinWithTruth(truth, hyps, min_visible, pred_source);
}

std::vector<DetectionFrame> tracksAsDetections(const std::vector<TrackFrame>& tracks) {
  std::vector<DetectionFrame> out;
  out.reserve(tracks.size());
  for (const TrackFrame& f : tracks) {
    DetectionFrame df;
    df.frame = f.frame;
    df.stamp = f.stamp;
    for (const Track& t : f.tracks) {
      const bool report = t.state == TrackState::Validated || (t.state == TrackState::Occluded && t.visible);
      if (!report) continue;
      Detection d;
      d.box = t.box;
      d.world_xyz = t.world_xyz;
      d.camera_xyz = Eigen::Vector3d::Constant(kNaN);  // tracks have no camera position: camera-frame matching fails loudly
      d.height = t.height;
      d.confidence = t.confidence;
      df.detections.push_back(std::move(d));
    }
    out.push_back(std::move(df));
  }
  return out;
}

}  // namespace rgbd_people::eval
