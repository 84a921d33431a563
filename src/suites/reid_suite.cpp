// Re-identification benchmarks on the synthetic world (thesis 4.1.9, Table 4.1; docs/reid.md,
// "Benchmarks"): every (subject, sequence) is its own small world with one person, rendered in
// parallel; the views' signatures of every method are computed as the frames are made, so that no
// frame is kept.
#include "rgbd_people/config/config.h"
#include "rgbd_people/suites/reid_suite.h"

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <thread>

#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/skeleton_estimator.h"
#include "rgbd_people/reid/matching.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "rgbd_people/core/parallel.h"
#include "rgbd_people/core/statistics.h"

namespace rgbd_people::suites {

namespace {

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& problem) {
  if (!ok) throw Error("reid suite", problem);
}

// ---- the suites' sequences ----------------------------------------------------------------------

// The kinds of sequence, also the last digit of PersonView::sequence (subject * 10 + kind).
// 5-7: the long-term BIWI-like sequences (thesis 4.2.7): Training on day one, Still and Walking on
// another day in other clothes and another room.
enum Kind {
  BiwiStill = 0, BiwiWalking = 1, IasTraining = 2, IasTestingA = 3, IasTestingB = 4,
  BiwiTraining = 5, BiwiStillDay2 = 6, BiwiWalkingDay2 = 7
};

struct SuiteDef {
  std::string name, description;
  int people = 0;
  int frames = 0;  // per sequence
  Kind gallery, probe;
  int probe_people = 0;  // subjects 1..probe_people have a probe sequence (0: all)
};

const std::vector<SuiteDef>& suiteDefs() {
  static const std::vector<SuiteDef> defs{
      {"biwi-like",
       "BIWI RGBD-ID-like: 28 people, lab; gallery = a Still sequence (standing 2-2.8 m away, turning "
       "slightly), probe = a Walking one (frontal and diagonal walks towards and away from the robot, "
       "back views), same clothes, Kinect 20-joint skeletons",
       28, 40, BiwiStill, BiwiWalking},
      {"ias-like-a",
       "IAS-Lab RGBD-ID-like TestingA: 11 people; gallery = Training (walk up to the robot, turn once on "
       "the spot, walk away, lab), probe = TestingA (the same in other clothes), NiTE 15-joint skeletons",
       11, 60, IasTraining, IasTestingA},
      {"ias-like-b",
       "IAS-Lab RGBD-ID-like TestingB: 11 people; gallery = Training, probe = TestingB (same clothes, "
       "office under another light, each person's brightness x0.45-0.55 or x1.5-1.7: the auto-exposure "
       "change), NiTE 15-joint skeletons",
       11, 60, IasTraining, IasTestingB},
      {"biwi-like-longterm-still",
       "BIWI RGBD-ID-like long-term (thesis 4.2.7): 50 people; gallery = Training (studio: turn once on the "
       "spot, two walks towards the robot), probe = Still for 28 of them (another day and room, other "
       "clothes), Kinect 20-joint skeletons",
       50, 60, BiwiTraining, BiwiStillDay2, 28},
      {"biwi-like-longterm-walking",
       "BIWI RGBD-ID-like long-term: 50 people; gallery = Training, probe = Walking for 28 of them (two "
       "frontal and two diagonal walks, another day and room, other clothes), Kinect 20-joint skeletons",
       50, 60, BiwiTraining, BiwiWalkingDay2, 28}};
  return defs;
}

const SuiteDef& suiteDef(const std::string& name) {
  for (const SuiteDef& d : suiteDefs())
    if (d.name == name) return d;
  std::string list;
  for (const SuiteDef& d : suiteDefs()) list += (list.empty() ? "" : ", ") + d.name;
  throw Error("reid suite", "unknown suite '" + name + "' (suites: " + list + ")");
}

sim::ScriptStep walkTo(const Eigen::Vector2d& to, double speed) {
  sim::ScriptStep s;
  s.kind = sim::ScriptStep::Kind::Walk;
  s.to = {to};
  s.speed = speed;
  return s;
}
sim::ScriptStep standFor(double duration, double face = std::numeric_limits<double>::quiet_NaN()) {
  sim::ScriptStep s;
  s.kind = sim::ScriptStep::Kind::Stand;
  s.duration = duration;
  s.face = face;
  return s;
}
sim::ScriptStep turnFor(double duration, double rate) {
  sim::ScriptStep s;
  s.kind = sim::ScriptStep::Kind::Turn;
  s.duration = duration;
  s.rate = rate;
  return s;
}

// Rough duration of a walk leg plus the quick turn (2.5 rad/s) a walk starts with when it points away.
double legTime(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double speed, double heading_change) {
  return (to - from).norm() / speed + std::abs(heading_change) / 2.5;
}

double sequenceFps(int frames, double duration) { return std::max(1.0, double(frames) / duration); }

// One sequence of one subject: a world with that person alone. The person's id is
// kind * 100 + subject so that the skeletal tracker's noise differs between sequences, while
// `body` = subject keeps the body (and, with the same outfit, the clothes) across them.
sim::Scenario sequenceScenario(Kind kind, int subject, std::uint64_t seed, int frames) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + std::uint64_t(subject) * 1000003ull + std::uint64_t(kind) * 7919ull + 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto U = [&](double a, double b) { return a + (b - a) * u(rng); };

  sim::Scenario s;
  s.name = "reid-suite-" + std::to_string(int(kind)) + "-" + std::to_string(subject);
  sim::PersonScript p;
  p.id = int(kind) * 100 + subject;
  p.body = std::uint64_t(subject);
  double duration = 0.0;
  const double speed = U(1.0, 1.2);

  if (kind == BiwiTraining) {
    // BIWI training routine: a turn on the spot (all views), then two walks towards the robot.
    s.room = "lab";
    s.skeleton = JointSet::Kinect20;
    s.robot.start = Eigen::Vector2d(0.5, 0.0);
    const Eigen::Vector2d r = s.robot.start;
    const Eigen::Vector2d at(r.x() + U(2.6, 3.0), r.y() + U(-0.2, 0.2));
    const Eigen::Vector2d near1(r.x() + U(1.9, 2.1), r.y() + U(-0.2, 0.2));
    const Eigen::Vector2d back(r.x() + U(3.2, 3.4), r.y() + U(-0.3, 0.3));
    const Eigen::Vector2d near2(r.x() + U(1.9, 2.1), r.y() + U(-0.2, 0.2));
    const double turn_rate = U(1.0, 1.3) * (u(rng) < 0.5 ? 1 : -1);
    const double turn_time = 2 * kPi / std::abs(turn_rate);
    p.start = at;
    p.start_heading = kPi + U(-0.1, 0.1);
    p.steps = {standFor(0.8), turnFor(turn_time, turn_rate), standFor(0.4), walkTo(near1, speed),
               walkTo(back, speed), walkTo(near2, speed)};
    duration = 0.8 + turn_time + 0.4 + legTime(at, near1, speed, 0) + legTime(near1, back, speed, kPi) +
               legTime(back, near2, speed, kPi) + 0.3;
  } else if (kind == BiwiStill || kind == BiwiWalking || kind == BiwiStillDay2 || kind == BiwiWalkingDay2) {
    const bool day2 = kind == BiwiStillDay2 || kind == BiwiWalkingDay2;
    // Day two: other clothes, another room (thesis B.2.1).
    s.room = day2 ? "office" : "lab";
    s.outfit = day2 ? 1 : 0;
    s.skeleton = JointSet::Kinect20;
    s.robot.start = day2 ? Eigen::Vector2d(-0.5, -0.9) : Eigen::Vector2d(0.5, 0.0);
    const double rx = s.robot.start.x();
    const double ry = s.robot.start.y();
    if (kind == BiwiStill || kind == BiwiStillDay2) {
      // Standing in front of the robot, small turns to either side (BIWI "Still").
      const double d = U(2.0, 2.8);
      p.start = Eigen::Vector2d(rx + d, ry + U(-0.3, 0.3));
      p.start_heading = kPi + U(-0.15, 0.15);
      const double rate = U(0.35, 0.55);
      p.steps = {standFor(U(1.0, 1.6)), turnFor(0.8, rate), standFor(U(0.6, 1.2)), turnFor(1.6, -rate),
                 standFor(U(0.6, 1.2)), turnFor(0.8, rate), standFor(U(1.0, 1.6))};
      for (const auto& st : p.steps) duration += st.duration;
    } else {
      // Two frontal and two diagonal walks towards and away from the robot (BIWI "Walking").
      const double far = U(3.2, 3.4), near = U(2.0, 2.2);
      const Eigen::Vector2d a(rx + far, ry + U(-0.2, 0.2));
      const Eigen::Vector2d b(rx + near, ry + U(-0.2, 0.2));
      const Eigen::Vector2d c(rx + far, ry + U(-0.55, -0.4));
      const Eigen::Vector2d d(rx + near, ry + U(0.3, 0.45));
      const Eigen::Vector2d e(rx + far, ry + U(-0.55, -0.4));
      p.start = a;
      p.start_heading = kPi;
      p.steps = {walkTo(b, speed), walkTo(c, speed), walkTo(d, speed), walkTo(e, speed)};
      duration = legTime(a, b, speed, 0) + legTime(b, c, speed, kPi) + legTime(c, d, speed, kPi) +
                 legTime(d, e, speed, kPi) + 0.3;
    }
  } else {
    // Walk up to the robot, turn once on the spot (every view), walk away (IAS-Lab RGBD-ID).
    s.skeleton = JointSet::Nite15;
    s.outfit = kind == IasTestingA ? 1 : 0;
    const bool office = kind == IasTestingB;
    s.room = office ? "office" : "lab";
    s.robot.start = office ? Eigen::Vector2d(-0.5, -0.9) : Eigen::Vector2d(0.5, 0.0);
    if (office) {
      // Another room, another light; the brightness of the whole image changes strongly (the Kinect's
      // auto-exposure settles at another level in the other room): darker or brighter per person.
      const bool darker = (subject % 2) == 1;
      const double k = darker ? U(0.45, 0.55) : U(1.5, 1.7);
      s.light = sim::Light{Eigen::Vector3d(-0.6, -0.2, 1.0), 0.4 * k, 0.6 * k};
    }
    const Eigen::Vector2d r = s.robot.start;
    const Eigen::Vector2d from(r.x() + U(3.2, 3.4), r.y() + U(-0.3, 0.3));
    const Eigen::Vector2d at(r.x() + U(2.2, 2.6), r.y() + U(-0.2, 0.2));
    const Eigen::Vector2d to(r.x() + U(3.2, 3.4), r.y() + U(-0.4, 0.4));
    const double turn_rate = U(1.3, 1.6) * (u(rng) < 0.5 ? 1 : -1);
    const double turn_time = 2 * kPi / std::abs(turn_rate);
    p.start = from;
    p.start_heading = std::atan2(at.y() - from.y(), at.x() - from.x());
    p.steps = {walkTo(at, speed), standFor(0.4), turnFor(turn_time, turn_rate), walkTo(to, speed)};
    duration = legTime(from, at, speed, 0) + 0.4 + turn_time + legTime(at, to, speed, kPi) + 0.3;
  }
  s.duration = duration;
  // The sequence's frames spread over the whole script (BIWI: 8-10 fps; here frames / duration).
  const double fps = sequenceFps(frames, duration);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", fps);
  s.sensor.emplace_back("frame_rate", buf);
  s.people.push_back(p);
  s.validate();
  return s;
}

struct Job {
  int subject = 0;
  Kind kind = BiwiStill;
  bool gallery = true;
};

std::vector<Job> jobsOf(const SuiteDef& def, int people) {
  std::vector<Job> jobs;
  const int with_probe = def.probe_people > 0 ? std::min(people, def.probe_people) : people;
  for (int s = 1; s <= people; ++s) {
    jobs.push_back({s, def.gallery, true});
    if (s <= with_probe) jobs.push_back({s, def.probe, false});
  }
  return jobs;
}

struct Resolved {
  const SuiteDef* def = nullptr;
  int people = 0, frames = 0;
};

Resolved resolve(const ReidSuiteOptions& o) {
  o.validate();
  Resolved r;
  r.def = &suiteDef(o.suite);
  r.people = o.people > 0 ? o.people : r.def->people;
  r.frames = o.frames > 0 ? o.frames : r.def->frames;
  return r;
}

// Renders one sequence and calls view(v) for each frame where the person has a tracker skeleton.
// The frame's images are the world's buffers: valid during the call only.
// With `forest` (ReidSuiteOptions::skeletons "estimated"), the skeleton of each frame where the person is
// seen is the project's own estimate (pose::SkeletonEstimator on the true person mask, the person's
// height as the bone-length prior as a detector would measure it) instead of the tracker-like one.
void renderSequence(const Job& job, std::uint64_t seed, int frames, bool faces, const Config& config,
                    const std::function<void(const reid::PersonView&)>& view,
                    const pose::BodyPartForest* forest = nullptr) {
  sim::Scenario sc = sequenceScenario(job.kind, job.subject, seed, frames);
  sc.faces = faces;
  const int id = sc.people.front().id;
  // The skeletal tracker's acquisition delay is counted in frames (of 30 Hz video): the same time
  // at this sequence's frame rate.
  Config c = config;
  const double fps = sequenceFps(frames, sc.duration);
  auto scaled = [&](int n) { return std::max(1, int(std::lround(n * fps / 30.0))); };
  c.sim_skeleton.acquisition_frames = scaled(config.sim_skeleton.acquisition_frames);
  c.sim_skeleton.nite_acquisition_frames = scaled(config.sim_skeleton.nite_acquisition_frames);
  sim::World world(sc, c, seed, std::size_t(frames));
  sim::WorldFrame wf;
  reid::PersonView v;
  std::optional<pose::SkeletonEstimator> estimator;
  if (forest) estimator.emplace(config.skeleton, *forest);
  while (world.next(wf)) {
    const PersonTruth* truth = nullptr;
    for (const PersonTruth& p : wf.truth.persons)
      if (p.id == id) truth = &p;
    if (!truth) continue;
    if (!estimator && !truth->tracker_skeleton) continue;
    v.frame = wf.sensor.frame;
    cv::compare(wf.sensor.person, cv::Scalar(id), v.mask, cv::CMP_EQ);
    if (estimator) {
      std::optional<Skeleton> s = estimator->estimate(v.frame, v.mask, id, std::nullopt, truth->height);
      if (!s) continue;
      v.skeleton = sc.skeleton == JointSet::Kinect20 ? *s : s->toJointSet(sc.skeleton);
    } else {
      v.skeleton = *truth->tracker_skeleton;
    }
    v.person = job.subject;
    v.sequence = job.subject * 10 + int(job.kind);
    view(v);
  }
}

// The forest of ReidSuiteOptions::skeletons "estimated" (loaded once, shared by the jobs), else empty.
std::optional<pose::BodyPartForest> suiteForest(const ReidSuiteOptions& o, const Config& config) {
  if (o.skeletons != "estimated") return std::nullopt;
  config.skeleton.validate();
  return pose::BodyPartForest::load(config.skeleton.model.empty() ? pose::defaultModelPath() : config.skeleton.model);
}

}  // namespace

void ReidSuiteOptions::validate() const {
  suiteDef(suite);
  require(!methods.empty(), "no method given");
  require(people >= 0 && people <= 200, "people must lie in [0, 200] (0 = the suite's)");
  require(frames >= 0 && frames <= 100000, "frames must lie in [0, 100000] (0 = the suite's)");
  require(jobs >= 1 && jobs <= 64, "jobs must lie in [1, 64]");
  require(skeletons == "tracker" || skeletons == "estimated",
          "skeletons must be tracker or estimated (got '" + skeletons + "')");
  std::set<std::string> seen;
  for (const std::string& m : methods) require(seen.insert(m).second, "method '" + m + "' given twice");
}

std::vector<std::pair<std::string, std::string>> reidSuites() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const SuiteDef& d : suiteDefs()) out.emplace_back(d.name, d.description);
  return out;
}

void generateReidViews(const ReidSuiteOptions& options, const Config& config,
                       const std::function<void(const reid::PersonView&, bool is_gallery)>& sink) {
  const Resolved r = resolve(options);
  const std::vector<Job> jobs = jobsOf(*r.def, r.people);
  const std::optional<pose::BodyPartForest> forest = suiteForest(options, config);
  std::mutex m;
  std::size_t done = 0;
  parallelFor(jobs.size(), options.jobs, [&](std::size_t i) {
    renderSequence(jobs[i], options.seed, r.frames, options.faces, config, [&](const reid::PersonView& v) {
      reid::PersonView copy = v;  // the world reuses its buffers: the sink may keep the view
      copy.frame.color = v.frame.color.clone();
      copy.frame.depth = v.frame.depth.clone();
      if (!v.frame.points.empty()) copy.frame.points = v.frame.points.clone();
      std::lock_guard<std::mutex> lock(m);
      sink(copy, jobs[i].gallery);
    }, forest ? &*forest : nullptr);
    std::lock_guard<std::mutex> lock(m);
    ++done;
    if (options.progress) options.progress(done, jobs.size());
  });
}

ReidMethodResult scoreSignatures(const ReidOptions& options, const std::vector<reid::Signature>& gallery_sigs,
                                 const std::vector<reid::Signature>& probe_sigs, std::vector<double> extract_ms,
                                 const std::function<void(const std::string&)>& log) {
  ReidMethodResult mr;
  mr.method = options.method;
  reid::Gallery gallery(options);
  for (const reid::Signature& s : gallery_sigs) gallery.add(s);
  mr.extract_ms = median(std::move(extract_ms));
  mr.gallery_frames = gallery.size();
  const std::vector<int> subjects = gallery.subjects();
  require(!subjects.empty(), mr.method + ": no usable gallery view");
  const std::set<int> known(subjects.begin(), subjects.end());
  std::vector<eval::ReidProbe> probes;
  std::vector<double> match_ms;
  std::size_t unknown = 0;
  for (const reid::Signature& s : probe_sigs) {
    if (!known.count(s.person)) {  // the subject has no usable gallery frame
      ++unknown;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<reid::SubjectMatch> ranked = gallery.rank(s);
    const auto t1 = std::chrono::steady_clock::now();
    match_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    eval::ReidProbe p;
    p.truth = s.person;
    p.sequence = s.sequence;
    for (const reid::SubjectMatch& sm : ranked) {
      p.ranking.push_back(sm.person);
      p.distances.push_back(sm.distance);
    }
    probes.push_back(std::move(p));
  }
  if (unknown && log)
    log(mr.method + ": " + std::to_string(unknown) + " probe frames of subjects without a gallery frame left out");
  mr.probe_frames = probes.size();
  mr.match_ms = median(std::move(match_ms));
  mr.scores = eval::scoreReid(probes, subjects);
  return mr;
}

ReidSuiteResult runReidSuite(const ReidSuiteOptions& options, const Config& config) {
  const Resolved r = resolve(options);
  config.reid.validate();
  const std::optional<pose::BodyPartForest> forest = suiteForest(options, config);
  const std::size_t nm = options.methods.size();
  std::vector<std::unique_ptr<reid::Extractor>> extractors;
  std::vector<ReidOptions> method_options;
  for (const std::string& name : options.methods) {
    ReidOptions o = config.reid;
    o.method = name;
    extractors.push_back(reid::makeExtractor(o));
    method_options.push_back(o);
  }
  auto log = [&](const std::string& line) {
    if (options.log) options.log(line);
  };

  // Signatures per job and method, and per-method extraction times (ms).
  const std::vector<Job> jobs = jobsOf(*r.def, r.people);
  struct JobOut {
    std::vector<std::vector<reid::Signature>> sigs;  // [method][view]
    std::vector<std::vector<double>> ms;              // [method][view]
    std::size_t views = 0, usable = 0;
  };
  std::vector<JobOut> outs(jobs.size());
  std::atomic<std::size_t> done{0};
  std::mutex log_mutex;
  log("reid suite " + r.def->name + ": " + std::to_string(r.people) + " people x (" + std::to_string(r.frames) +
      " gallery + " + std::to_string(r.frames) + " probe frames), " + std::to_string(nm) + " method(s), " +
      std::to_string(options.jobs) + " jobs");

  // Timings are of one thread: OpenCV's own worker threads are switched off meanwhile.
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  try {
    parallelFor(jobs.size(), options.jobs, [&](std::size_t i) {
      JobOut& out = outs[i];
      out.sigs.resize(nm);
      out.ms.resize(nm);
      renderSequence(jobs[i], options.seed, r.frames, options.faces, config, [&](const reid::PersonView& v) {
        ++out.views;
        if (!reid::usableView(v, config.reid)) return;
        ++out.usable;
        for (std::size_t m = 0; m < nm; ++m) {
          const auto t0 = std::chrono::steady_clock::now();
          reid::Signature s = extractors[m]->compute(v);
          const auto t1 = std::chrono::steady_clock::now();
          out.ms[m].push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
          out.sigs[m].push_back(std::move(s));
        }
      }, forest ? &*forest : nullptr);
      std::lock_guard<std::mutex> lock(log_mutex);
      const std::size_t k = ++done;
      if (options.progress) options.progress(k, jobs.size());
      if (options.log && (k % 10 == 0 || k == jobs.size())) {
        options.log("reid suite " + r.def->name + ": " + std::to_string(k) + "/" + std::to_string(jobs.size()) +
                    " sequences");
      }
    });
  } catch (...) {
    cv::setNumThreads(cv_threads);
    throw;
  }
  cv::setNumThreads(cv_threads);

  ReidSuiteResult result;
  result.suite = r.def->name;
  result.seed = options.seed;
  std::size_t views = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    (jobs[i].gallery ? result.gallery_views : result.probe_views) += outs[i].usable;
    views += outs[i].views;
  }
  log("reid suite " + r.def->name + ": " + std::to_string(views) + " views with a skeleton, " +
      std::to_string(result.gallery_views) + " gallery + " + std::to_string(result.probe_views) + " probe usable");

  for (std::size_t m = 0; m < nm; ++m) {
    std::vector<reid::Signature> gallery, probes;
    std::vector<double> extract_ms;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      extract_ms.insert(extract_ms.end(), outs[i].ms[m].begin(), outs[i].ms[m].end());
      std::vector<reid::Signature>& to = jobs[i].gallery ? gallery : probes;
      for (reid::Signature& s : outs[i].sigs[m]) to.push_back(std::move(s));
      outs[i].sigs[m].clear();
    }
    ReidMethodResult mr = scoreSignatures(method_options[m], gallery, probes, std::move(extract_ms), log);
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: rank-1 %.1f %%, nAUC %.1f %%, R1 multi %.1f %%, extract %.2f ms, match %.3f ms",
                  mr.method.c_str(), 100 * mr.scores.rank1, 100 * mr.scores.nauc, 100 * mr.scores.rank1_multi,
                  mr.extract_ms, mr.match_ms);
    log("reid suite " + r.def->name + ": " + buf);
    result.methods.push_back(std::move(mr));
  }
  return result;
}

}  // namespace rgbd_people::suites
