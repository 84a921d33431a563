// The tracking benchmark on the synthetic world (docs/tracking-benchmark.md).
#include "rgbd_people/config/config.h"
#include "rgbd_people/suites/tracking_suite.h"

#include <algorithm>
#include <iomanip>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <opencv2/core.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/signature.h"
#include "rgbd_people/pipeline/people_tracker.h"
#include "rgbd_people/reid/track_linker.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "rgbd_people/pipeline/tracking_pipeline.h"
#include "rgbd_people/track/tracker.h"
#include "plot.h"
#include "rgbd_people/core/parallel.h"
#include "rgbd_people/core/statistics.h"

namespace fs = std::filesystem;

namespace rgbd_people::suites {

namespace {

void require(bool ok, const std::string& problem) {
  if (!ok) throw Error("tracking suite", problem);
}

// A video detected once: every candidate (with its colours) per frame, so that tracker variants and
// detection thresholds can be replayed without rendering and detecting again.
struct DetectedVideo {
  SuiteVideo video;
  std::vector<std::optional<track::TrackerInput>> inputs;  // per frame; detections = every candidate
  std::vector<FrameTruth> truth;
  std::vector<double> detect_ms;
  // Re-identification runs only: per frame, per detection of `inputs` (same order), its signature
  // (null: below the detection threshold, no truth person within 0.5 m, or no usable view).
  std::vector<std::vector<std::shared_ptr<const reid::Signature>>> signatures;
  std::vector<double> signature_ms;  // per signature computed
  std::size_t signature_misses = 0;
};

double thresholdOf(const DetectorOptions& d);

// The signature of one detection from the truth person nearest to it on the ground (camera x-z
// plane, <= 0.5 m): that person's pixels (with depth) as the mask and the simulated skeletal
// tracker's skeleton. The truth id only selects the pixels and the skeleton; the linker never sees it.
std::shared_ptr<const reid::Signature> detectionSignature(const Detection& d, const sim::WorldFrame& wf,
                                                          const reid::Extractor& extractor,
                                                          const ReidOptions& options) {
  const PersonTruth* best = nullptr;
  double best_d = 0.5;
  for (const PersonTruth& p : wf.truth.persons) {
    const double dx = p.centroid_camera.x() - d.camera_xyz.x(), dz = p.centroid_camera.z() - d.camera_xyz.z();
    const double dist = std::hypot(dx, dz);
    if (dist <= best_d) {
      best_d = dist;
      best = &p;
    }
  }
  if (!best || !best->tracker_skeleton) return nullptr;
  const Frame& f = wf.sensor.frame;
  if (wf.sensor.person.empty() || f.depth.empty() || wf.sensor.person.size() != f.depth.size()) return nullptr;
  reid::PersonView view;
  view.frame = f;
  cv::bitwise_and(cv::Mat(wf.sensor.person == best->id), cv::Mat(f.depth > 0), view.mask);  // NaN > 0 is false
  view.skeleton = *best->tracker_skeleton;
  if (!reid::usableView(view, options)) return nullptr;
  auto sig = std::make_shared<reid::Signature>(extractor.compute(view));
  sig->person = -1;  // the linker must not see the truth
  return sig;
}

/// `mount`: the detector is given the scenario's camera mount (its sensor.mount_height and
/// mount_tilt_deg overrides) as `--camera-height` / `--camera-pitch` would (the mount-like suite);
/// `mount_pitch` false: only the height (the tilt then comes from the frames' IMU, sensor.imu).
DetectedVideo detectVideo(const SuiteVideo& v, const Config& config, std::uint64_t seed, std::size_t frames,
                          bool with_signatures = false, bool mount = false, bool mount_pitch = true) {
  DetectedVideo out;
  out.video = v;
  const sim::Scenario scenario = sim::scenario(v.scenario, seed);
  sim::World world(scenario, config, seed, frames);
  Config detect_only = config;  // the tracks are replayed later (replay): no linking here
  if (mount) {
    detect_only.ground.camera_height = world.config().sensor.mount_height;
    if (mount_pitch) detect_only.ground.camera_pitch_deg = -world.config().sensor.mount_tilt_deg;
  }
  detect_only.reid_track.enabled = false;
  track::TrackingPipeline pipeline(detect_only);
  sim::WorldFrame wf;
  const int max_samples = config.color_classifier.max_samples;
  std::unique_ptr<reid::Extractor> extractor;
  if (with_signatures) extractor = reid::makeExtractor(config.reid);
  const double thr = thresholdOf(config.detector), thr_depth = config.detector.min_confidence_depth;
  while (world.next(wf)) {
    track::PipelineResult r = pipeline.process(wf.sensor.frame);
    out.detect_ms.push_back(r.detect_ms);
    if (r.input) {
      track::TrackerInput in = std::move(*r.input);
      in.detections.detections.clear();
      for (detect::Candidate& c : r.detection.candidates) {
        if (!(c.detection.box.area() > 0)) continue;
        std::vector<cv::Vec3b>& col = c.detection.colors;
        if (max_samples > 0 && col.size() > std::size_t(max_samples)) {  // the histogram's own striding
          std::vector<cv::Vec3b> kept;
          kept.reserve(std::size_t(max_samples));
          for (int k = 0; k < max_samples; ++k) kept.push_back(col[std::size_t(k) * col.size() / std::size_t(max_samples)]);
          col = std::move(kept);
        }
        in.detections.detections.push_back(std::move(c.detection));
      }
      if (extractor) {
        std::vector<std::shared_ptr<const reid::Signature>> sigs;
        for (const Detection& d : in.detections.detections) {
          // Only detections the full method keeps (replay drops the others before tracking).
          if (d.confidence < (d.has_image_confidence ? thr : thr_depth)) {
            sigs.emplace_back();
            continue;
          }
          const auto t0 = std::chrono::steady_clock::now();
          // global-hist: the detection's own colour samples (no truth, no skeleton: the live path);
          // other methods: the truth person's mask and simulated skeleton.
          if (config.reid.method == "global-hist")
            sigs.push_back(std::make_shared<const reid::Signature>(reid::colorSamplesSignature(d.colors, config.reid)));
          else
            sigs.push_back(detectionSignature(d, wf, *extractor, config.reid));
          if (sigs.back())
            out.signature_ms.push_back(
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
          else
            ++out.signature_misses;
        }
        out.signatures.push_back(std::move(sigs));
      }
      out.inputs.push_back(std::move(in));
    } else {
      out.inputs.push_back(std::nullopt);
      if (extractor) out.signatures.emplace_back();
    }
    wf.truth.index = wf.sensor.frame.index;
    for (PersonTruth& p : wf.truth.persons) {  // the suite needs no skeletons
      p.skeleton.reset();
      p.tracker_skeleton.reset();
      // Beyond the sensor's depth range nobody can be detected: such people are "don't care"
      // (the evaluation treats visible_fraction < min_visible so).
      if (p.centroid_camera.z() > config.sensor.max_range) p.visible_fraction = 0.0;
    }
    out.truth.push_back(std::move(wf.truth));
  }
  return out;
}

double thresholdOf(const DetectorOptions& d) { return d.imageThreshold(); }

// Replays a detected video through a fresh tracker with `config`'s tracker options, keeping the
// candidates above `config`'s detection thresholds; with `linker_stats`, the tracker's output goes
// through a fresh reid::TrackLinker (config.reid_track) fed with the cached signatures.
std::vector<TrackFrame> replay(const DetectedVideo& v, const Config& config, std::vector<double>* track_ms = nullptr,
                               reid::TrackLinkerStats* linker_stats = nullptr) {
  // The live tracking stage (track::PeopleTracker), its linker on only for the re-identification
  // variants, comparing the cached signatures (of config.reid.method).
  Config c = config;
  c.reid_track.enabled = linker_stats != nullptr;
  if (linker_stats) require(v.signatures.size() == v.inputs.size(), "re-identification needs the signatures of the detections");
  track::PeopleTracker people(c, c.reid);
  track::Tracker& tracker = people.tracker();
  const bool linking = people.linker() != nullptr;
  const double thr = thresholdOf(config.detector), thr_depth = config.detector.min_confidence_depth;
  std::vector<TrackFrame> out;
  out.reserve(v.inputs.size());
  for (std::size_t k = 0; k < v.inputs.size(); ++k) {
    const std::int64_t index = v.truth[k].index;
    if (!v.inputs[k]) {  // no pose for this frame: an empty frame, as TrackingPipeline gives it
      track::TrackerInput empty;
      empty.detections.frame = index;
      empty.detections.stamp = v.truth[k].stamp;
      TrackFrame f = tracker.update(empty);
      f.frame = index;
      out.push_back(people.link(f, std::map<int, reid::Signature>{}));
      continue;
    }
    track::TrackerInput in = *v.inputs[k];
    in.min_confidence = thr;
    in.min_confidence_depth = thr_depth;
    auto& d = in.detections.detections;
    // Keep the detections above the thresholds; sigs is keyed by the index among the kept ones
    // (Track::detection).
    std::map<int, reid::Signature> sigs;
    std::vector<Detection> kept;
    kept.reserve(d.size());
    for (std::size_t j = 0; j < d.size(); ++j) {
      if (d[j].confidence < (d[j].has_image_confidence ? thr : thr_depth)) continue;
      if (linking && j < v.signatures[k].size() && v.signatures[k][j]) sigs.emplace(int(kept.size()), *v.signatures[k][j]);
      kept.push_back(std::move(d[j]));
    }
    d = std::move(kept);
    const auto t0 = std::chrono::steady_clock::now();
    TrackFrame f = tracker.update(in);
    if (track_ms) track_ms->push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    f.frame = index;
    out.push_back(people.link(f, sigs));
  }
  if (linker_stats) *linker_stats = people.linker()->stats();
  return out;
}

SequenceScore score(const DetectedVideo& v, const std::vector<TrackFrame>& tracks, double min_visible,
                    eval::MotAccumulator* acc3_out = nullptr) {
  SequenceScore s;
  s.video = v.video;
  s.frames = v.truth.size();
  const std::vector<eval::MotFrame> frames = eval::motFramesFromTracks(tracks, v.truth, min_visible);
  eval::MotOptions o2;
  o2.mode = eval::MotMode::Box2D;
  eval::MotOptions o3;
  o3.mode = eval::MotMode::Position3D;
  const eval::MotAccumulator a2 = eval::accumulate(frames, o2, v.video.scenario);
  eval::MotAccumulator a3 = eval::accumulate(frames, o3, v.video.scenario);
  s.d2 = eval::computeMetrics(a2);
  s.d3 = eval::computeMetrics(a3);
  s.h2 = eval::computeHota(eval::hotaFrames(frames, o2, v.video.scenario));
  s.h3 = eval::computeHota(eval::hotaFrames(frames, o3, v.video.scenario));
  if (acc3_out) *acc3_out = std::move(a3);
  return s;
}

struct Variant {
  std::string group, name, key;
  double value = 0;
  std::function<void(Config&)> apply;
  bool detector = false;  // changes the detection itself: detect again
  bool same_as_full = false;  // a sweep point at the full method's own value: its scores are copied
  bool reid = false;      // the tracker's output goes through the track linker
  bool mount = false;     // the detector is given each scenario's camera mount (detectVideo)
  bool mount_pitch = true;  // ... its pitch too (else only the height)
};

std::vector<Variant> variants(const Config& full, const std::string& ablations, bool reid, const std::string& suite) {
  std::vector<Variant> v;
  v.push_back({"full", "full method", "", 0, [](Config&) {}, false});
  if (suite == "mount-like") {  // the suite's point: the same videos with the mount given (issue 27)
    Variant m{"ground", "camera mount given (--camera-height, --camera-pitch)", "", 0, [](Config&) {}, true};
    m.mount = true;
    v.push_back(m);
    // What a robot with an accelerometer in its camera knows: the height, and the tilt from gravity.
    Variant g{"ground", "camera height given, tilt from an IMU (--camera-height, sensor_msgs/Imu)", "", 0,
              [](Config& c) { c.sensor.imu = true; }, true};
    g.mount = true;
    g.mount_pitch = false;
    v.push_back(g);
  }
  if (reid) {
    v.push_back({"reid", "re-identification (" + full.reid.method + ")", "", 0, [](Config&) {}, false, false, true});
    // The linker's distance limit and vote share, replayed on the same detections and signatures.
    for (double x : {0.0, 500.0, 1000.0, 1500.0, 2000.0, 3000.0}) {
      std::ostringstream n;
      n << "reid_track.max_distance=" << x;
      v.push_back({"reid sweep", n.str(), "reid_track.max_distance", x,
                   [x](Config& c) { c.reid_track.max_distance = x; }, false, false, true});
    }
    for (double x : {0.5, 0.8, 1.0}) {
      std::ostringstream n;
      n << "reid_track.vote_fraction=" << x;
      v.push_back({"reid sweep", n.str(), "reid_track.vote_fraction", x,
                   [x](Config& c) { c.reid_track.vote_fraction = x; }, false, false, true});
    }
    for (double x : {0.0, 0.2, 0.3, 0.5}) {
      std::ostringstream n;
      n << "reid_track.hold_time=" << x;
      v.push_back({"reid sweep", n.str(), "reid_track.hold_time", x, [x](Config& c) { c.reid_track.hold_time = x; },
                   false, false, true});
    }
    for (double x : {2.0, 3.0}) {
      std::ostringstream n;
      n << "reid_track.min_frames=" << x;
      v.push_back({"reid sweep", n.str(), "reid_track.min_frames", x,
                   [x](Config& c) { c.reid_track.min_frames = int(x); }, false, false, true});
      std::ostringstream n2;
      n2 << "reid_track.min_frames=" << x << ", hold_time=0.3";
      v.push_back({"reid sweep", n2.str(), "", x,
                   [x](Config& c) {
                     c.reid_track.min_frames = int(x);
                     c.reid_track.hold_time = 0.3;
                   },
                   false, false, true});
    }
  }
  if (ablations == "none") return v;
  auto add = [&](const std::string& group, const std::string& name, std::function<void(Config&)> f, bool det = false) {
    v.push_back({group, name, "", 0, std::move(f), det});
  };
  auto sweep = [&](const std::string& group, const std::string& key, const std::vector<double>& values,
                   std::function<void(Config&, double)> f, double current, bool det = false) {
    bool seen = false;
    std::vector<double> xs = values;
    for (double x : values) seen |= std::abs(x - current) < 1e-12;
    if (!seen) xs.push_back(current);
    std::sort(xs.begin(), xs.end());
    for (double x : xs) {
      std::ostringstream n;
      n << key << "=" << x;
      v.push_back({group, n.str(), key, x, [f, x](Config& c) { f(c, x); }, det, std::abs(x - current) < 1e-12});
    }
  };
  add("appearance", "no appearance term", [](Config& c) { c.tracker.appearance = AppearanceMode::None; });
  add("appearance", "fixed classifier", [](Config& c) { c.tracker.appearance = AppearanceMode::Fixed; });
  add("appearance", "Bhattacharyya histogram distance", [](Config& c) { c.tracker.appearance = AppearanceMode::Bhattacharyya; });
  add("motion", "no velocity in the measurement", [](Config& c) { c.tracker.use_velocity = false; });
  for (track::ColorSpace cs : {track::ColorSpace::RGB, track::ColorSpace::HSV, track::ColorSpace::Lab, track::ColorSpace::Luv})
    if (full.color_classifier.color_space != cs)
      add("color space", enumName(cs), [cs](Config& c) { c.color_classifier.color_space = cs; });
  sweep("sweep", "tracker.appearance_weight", {0, 3, 10, 30, 100, 300},
        [](Config& c, double x) { c.tracker.appearance_weight = x; }, full.tracker.appearance_weight);
  sweep("sweep", "tracker.motion_weight", {0.1, 0.25, 0.5, 1, 2, 5}, [](Config& c, double x) { c.tracker.motion_weight = x; },
        full.tracker.motion_weight);
  sweep("sweep", "tracker.detector_weight", {0, 0.5, 1, 2, 5}, [](Config& c, double x) { c.tracker.detector_weight = x; },
        full.tracker.detector_weight);
  const double thr = thresholdOf(full.detector);
  sweep("sweep", "detection threshold", {thr - 0.5, thr - 0.25, thr, thr + 0.25, thr + 0.5, thr + 1.0},
        [](Config& c, double x) {
          if (c.detector.classifier == ImageClassifier::Pcl) c.detector.min_confidence_pcl = x;
          else c.detector.min_confidence_opencv = x;
        },
        thr);
  sweep("sweep", "tracker.green_offset", {0.25, 0.5, 0.75, 1.0, 1.5}, [](Config& c, double x) { c.tracker.green_offset = x; },
        full.tracker.green_offset);
  sweep("sweep", "tracker.occluded_box_time", {0, 0.15, 0.3, 0.6, 1.0, 3.0},
        [](Config& c, double x) { c.tracker.occluded_box_time = x; }, full.tracker.occluded_box_time);
  sweep("sweep", "color_classifier.selectors", {10, 25, 50, 100, 150},
        [](Config& c, double x) { c.color_classifier.selectors = int(x); }, full.color_classifier.selectors);
  if (ablations == "all") {
    add("detector", "no sub-clustering", [](Config& c) { c.detector.subclustering = false; }, true);
    sweep("detector", "detector.voxel_size", {0.06, 0.1, 0.15}, [](Config& c, double x) { c.detector.voxel_size = x; },
          full.detector.voxel_size, true);
    sweep("detector", "detector.heads_min_distance", {0.2, 0.3, 0.5},
          [](Config& c, double x) { c.detector.heads_min_distance = x; }, full.detector.heads_min_distance, true);
  }
  return v;
}

// ---- the stress test -----------------------------------------------------------------------

cv::Rect2d boxOf(const Pose& camera_from_world, const Intrinsics& K, const Track& t) {
  const cv::Rect2d box = track::personBox(camera_from_world, K, t.world_xyz.head<2>(), t.height > 0.5 ? t.height : 1.7);
  return track::boxCentreInImage(box, K) ? box : cv::Rect2d();
}

}  // namespace

sim::Scenario staticCameraScenario(const std::string& name, int camera, std::uint64_t seed) {
  struct Cam {
    Eigen::Vector2d at;
    double heading;
  };
  static const Cam cams[] = {{{0.5, 0.0}, 0.0}, {{8.0, -0.6}, M_PI}, {{3.4, 3.1}, -M_PI / 2}};
  if (camera < 0 || camera > 2) throw Error("staticCameraScenario", "camera must be 0, 1 or 2, not " + std::to_string(camera));
  sim::Scenario sc = sim::scenario(name, seed);
  sc.robot.motion = sim::RobotScript::Motion::Still;
  sc.robot.start = cams[camera].at;
  sc.robot.start_heading = cams[camera].heading;
  return sc;
}

eval::MotFrame fusedMotFrame(const FrameTruth& truth, const Pose& world_from_camera, const Intrinsics& K,
                             const TrackFrame& tracks, std::int64_t seq, double min_visible) {
  eval::MotFrame mf;
  mf.frame = seq;
  for (const PersonTruth& t : truth.persons) {
    eval::MotObject o;
    o.id = t.id;
    o.box = t.box;
    o.dont_care = t.visible_fraction < min_visible;
    mf.truth.push_back(o);
  }
  const Pose cw = world_from_camera.inverse();
  for (const Track& t : tracks.tracks) {
    if (t.state != TrackState::Validated && t.state != TrackState::Occluded) continue;
    eval::MotObject o;
    o.id = t.id;
    o.box = boxOf(cw, K, t);
    if (o.box.area() > 0) mf.hypotheses.push_back(o);
  }
  return mf;
}

namespace {

StressResult runStress(const Config& base, std::uint64_t seed, std::size_t frames, double min_visible, int jobs) {
  StressResult r;
  r.scenario = "ktp-random-walk-still";
  // Three static, calibrated cameras (staticCameraScenario), 30 Hz each; a random 32 % of their
  // frames is processed.
  const std::size_t cameras = 3;
  Config cfg = base;
  cfg.tracker.world_frame = WorldFrameMode::SensorPose;
  // Render the three streams (in parallel) and detect on the processed frames only.
  struct Processed {
    double stamp;
    std::int64_t index;
    track::TrackerInput input;
    FrameTruth truth;
    Pose world_from_camera;
    Intrinsics K;
  };
  std::vector<std::vector<Processed>> per_cam(cameras);
  std::vector<std::size_t> offered(cameras, 0);
  parallelFor(cameras, jobs, [&](std::size_t c) {
    sim::Scenario sc = staticCameraScenario(r.scenario, int(c), seed);
    Config cc = cfg;
    sim::World world(sc, cc, seed + 1000 * (c + 1), frames);
    detect::PeopleDetector detector(cc.detector, cc.ground);
    std::mt19937_64 rng(seed * 7919 + c);
    std::bernoulli_distribution keep(0.32);
    sim::WorldFrame wf;
    while (world.next(wf)) {
      ++offered[c];
      const bool take = keep(rng);
      if (!take) continue;
      const Frame& f = wf.sensor.frame;
      const detect::DetectionResult d = detector.detect(f);
      if (!f.sensor_pose) continue;
      Processed p;
      p.stamp = f.stamp;
      p.index = f.index;
      p.input.detections = d.frame;
      p.input.detections.stamp = f.stamp;
      p.input.detections.frame = f.index;
      p.input.detections.sensor_id = "camera" + std::to_string(c + 1);
      p.input.world_from_camera = *f.sensor_pose;
      p.input.min_confidence = thresholdOf(cc.detector);
      p.input.min_confidence_depth = cc.detector.min_confidence_depth;
      p.input.view = f.color_intrinsics;
      p.truth = wf.truth;
      p.world_from_camera = *f.sensor_pose;
      p.K = f.color_intrinsics;
      per_cam[c].push_back(std::move(p));
    }
  });
  std::vector<Processed> all;
  for (auto& v : per_cam)
    for (auto& p : v) all.push_back(std::move(p));
  std::stable_sort(all.begin(), all.end(), [](const Processed& a, const Processed& b) { return a.stamp < b.stamp; });
  for (std::size_t n : offered) r.frames_offered += n;
  r.frames_processed = all.size();
  track::Tracker tracker(cfg.tracker, cfg.color_classifier);
  track::FrameFuser fuser(cfg.tracker.max_delay);
  std::vector<eval::MotFrame> frames_eval;
  std::int64_t seq = 0;
  auto evaluate = [&](const Processed& p, const TrackFrame& tf) {
    frames_eval.push_back(fusedMotFrame(p.truth, p.world_from_camera, p.K, tf, seq++, min_visible));
  };
  // The fuser releases frames in stamp order; each processed frame is evaluated right after the
  // tracker has taken it.
  std::map<std::pair<std::string, std::int64_t>, const Processed*> by_key;
  for (const Processed& p : all) by_key[{p.input.detections.sensor_id, p.index}] = &p;
  auto consume = [&](std::vector<track::TrackerInput> ready) {
    for (track::TrackerInput& in : ready)
      evaluate(*by_key.at({in.detections.sensor_id, in.detections.frame}), tracker.update(in));
  };
  for (const Processed& p : all) consume(fuser.push(p.input));
  consume(fuser.flush());
  eval::MotOptions o2;
  r.d2 = eval::computeMetrics(eval::accumulate(frames_eval, o2, "stress test"));
  return r;
}

}  // namespace

void TrackingSuiteOptions::validate() const {
  require(suite == "ktp-like" || suite == "mount-like", "unknown suite '" + suite + "' (known: ktp-like, mount-like)");
  require(ablations == "none" || ablations == "tracker" || ablations == "all",
          "ablations must be none, tracker or all (got '" + ablations + "')");
  require(jobs >= 1 && jobs <= 64, "jobs must be in [1, 64]");
  require(std::isfinite(min_visible) && min_visible >= 0 && min_visible <= 1, "min_visible must be in [0, 1]");
}

std::vector<SuiteVideo> suiteVideos(const std::string& suite) {
  require(suite == "ktp-like" || suite == "mount-like", "unknown suite '" + suite + "' (known: ktp-like, mount-like)");
  std::vector<SuiteVideo> v;
  if (suite == "mount-like") {  // floors that return no depth, camera heights 0.5-1.8 m, pitch -30..+15 deg
    for (const char* name : {"mount-h0.5-up15", "mount-h0.8-level", "mount-h1.2-down10", "mount-h1.8-down30"})
      v.push_back({name, "mount", "still"});
    return v;
  }
  for (const char* motion : {"still", "translation", "rotation", "arc"})
    for (const char* sit : {"back-and-forth", "random-walk", "side-by-side", "running", "group"})
      v.push_back({std::string("ktp-") + sit + "-" + motion, sit, motion});
  return v;
}

TrackingSuiteResult runTrackingSuite(const Config& config, const TrackingSuiteOptions& options) {
  options.validate();
  const auto t_start = std::chrono::steady_clock::now();
  auto log = [&](const std::string& m) {
    if (options.log) options.log(m);
  };
  TrackingSuiteResult result;
  result.suite = options.suite;
  result.seed = options.seed;
  const std::vector<SuiteVideo> videos = suiteVideos(options.suite);
  const std::vector<Variant> vars = variants(config, options.ablations, options.reid, options.suite);
  if (options.reid) {  // fail before the long detection stage
    config.reid.validate();
    config.reid_track.validate();
    (void)reid::makeExtractor(config.reid);
  }

  // Stage 1: simulate and detect every video with the full method's detector.
  auto detectAll = [&](const Config& c, const std::string& what, bool mount = false, bool mount_pitch = true) {
    std::vector<DetectedVideo> detected(videos.size());
    std::atomic<std::size_t> done{0};
    std::mutex m;
    parallelFor(videos.size(), options.jobs, [&](std::size_t i) {
      detected[i] = detectVideo(videos[i], c, options.seed, options.frames, options.reid && &c == &config, mount,
                                 mount_pitch);
      std::lock_guard<std::mutex> lock(m);
      log(what + ": " + videos[i].scenario + " (" + std::to_string(detected[i].truth.size()) + " frames, " +
          std::to_string(++done) + "/" + std::to_string(videos.size()) + ")");
    });
    return detected;
  };
  const std::vector<DetectedVideo> base = detectAll(config, "detected");
  std::vector<double> detect_ms;
  for (const DetectedVideo& d : base) {
    detect_ms.insert(detect_ms.end(), d.detect_ms.begin(), d.detect_ms.end());
    result.frames += d.truth.size();
  }
  result.detect_ms = median(detect_ms);
  if (options.reid) {
    std::vector<double> sig_ms;
    for (const DetectedVideo& d : base) {
      sig_ms.insert(sig_ms.end(), d.signature_ms.begin(), d.signature_ms.end());
      result.signature_misses += d.signature_misses;
    }
    result.signatures = sig_ms.size();
    result.signature_ms = median(sig_ms);
  }

  // Stage 2: every variant.
  for (const Variant& var : vars) {
    if (var.same_as_full && !result.variants.empty()) {  // the full method at its own value
      VariantScore vs = result.variants.front();
      vs.group = var.group;
      vs.name = var.name + " (default)";
      vs.key = var.key;
      vs.value = var.value;
      result.variants.push_back(std::move(vs));
      continue;
    }
    Config c = config;
    var.apply(c);
    std::vector<DetectedVideo> redetected;
    if (var.detector) redetected = detectAll(c, var.name, var.mount, var.mount_pitch);
    const std::vector<DetectedVideo>& src = var.detector ? redetected : base;
    VariantScore vs;
    vs.group = var.group;
    vs.name = var.name;
    vs.key = var.key;
    vs.value = var.value;
    vs.reid = var.reid;
    vs.videos.resize(src.size());
    std::vector<eval::MotAccumulator> acc3(src.size());
    std::vector<std::vector<double>> tms(src.size());
    std::vector<reid::TrackLinkerStats> lstats(src.size());
    const bool is_full = &var == &vars.front();
    parallelFor(src.size(), options.jobs, [&](std::size_t i) {
      const std::vector<TrackFrame> tracks =
          replay(src[i], c, is_full ? &tms[i] : nullptr, var.reid && !var.detector ? &lstats[i] : nullptr);
      vs.videos[i] = score(src[i], tracks, options.min_visible, is_full ? &acc3[i] : nullptr);
    });
    for (const reid::TrackLinkerStats& l : lstats) {
      vs.linker.decided += l.decided;
      vs.linker.relinked += l.relinked;
      vs.linker.no_candidate += l.no_candidate;
      vs.linker.timed_out += l.timed_out;
      vs.linker.from_occluded += l.from_occluded;
      vs.linker.held_frames += l.held_frames;
    }
    std::vector<eval::MotMetrics> m2, m3;
    std::vector<eval::HotaMetrics> hm2, hm3;
    for (const SequenceScore& s : vs.videos) {
      m2.push_back(s.d2);
      m3.push_back(s.d3);
      hm2.push_back(s.h2);
      hm3.push_back(s.h3);
    }
    vs.d2 = eval::overallMetrics(m2);
    vs.d3 = eval::overallMetrics(m3);
    vs.h2 = eval::combineHota(hm2);
    vs.h3 = eval::combineHota(hm3);
    if (is_full) {
      std::vector<double> all_ms;
      for (auto& t : tms) all_ms.insert(all_ms.end(), t.begin(), t.end());
      result.track_ms = median(all_ms);
      // MOTP by distance from the sensor (thesis Fig. 3.17).
      const std::vector<double> edges = {0, 1, 2, 3, 4, 5, 6, 8, 100};
      result.ranges.clear();
      for (std::size_t b = 0; b + 1 < edges.size(); ++b) result.ranges.push_back({edges[b], edges[b + 1], 0, 0, 0});
      auto bin = [&](double d) {
        for (std::size_t b = 0; b < result.ranges.size(); ++b)
          if (d >= result.ranges[b].from && d < result.ranges[b].to) return b;
        return result.ranges.size() - 1;
      };
      std::vector<double> sum(result.ranges.size(), 0.0);
      for (std::size_t i = 0; i < src.size(); ++i) {
        std::map<std::pair<std::int64_t, int>, double> range;
        for (const FrameTruth& t : src[i].truth)
          for (const PersonTruth& p : t.persons) {
            range[{t.index, p.id}] = p.centroid_camera.norm();
            if (p.visible_fraction >= options.min_visible) ++result.ranges[bin(p.centroid_camera.norm())].instances;
          }
        for (const eval::MotEvent& e : acc3[i].events()) {
          if (e.type != eval::MotEventType::Match && e.type != eval::MotEventType::Switch) continue;
          const auto it = range.find({e.frame, e.object});
          if (it == range.end()) continue;
          const std::size_t b = bin(it->second);
          ++result.ranges[b].matched;
          sum[b] += e.distance;
        }
      }
      for (std::size_t b = 0; b < result.ranges.size(); ++b)
        result.ranges[b].motp = result.ranges[b].matched ? sum[b] / double(result.ranges[b].matched) : 0.0;
    }
    log("variant " + var.name + ": 2D MOTA " + std::to_string(vs.d2.mota) + ", 3D MOTA " + std::to_string(vs.d3.mota) +
        ", ID switches " + std::to_string(vs.d2.idsw));
    result.variants.push_back(std::move(vs));
  }

  if (options.stress) {
    log("stress test: three cameras, 32 % of their frames processed");
    result.stress = runStress(config, options.seed, options.frames, options.min_visible, options.jobs);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

// ---- report --------------------------------------------------------------------------------

namespace {

std::string pct(double x) {
  if (!std::isfinite(x)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100.0 * x);
  return b;
}
std::string metres(double x) {
  if (!std::isfinite(x)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f m", x);
  return b;
}
double ratio(std::size_t a, std::size_t b) { return b ? double(a) / double(b) : std::nan(""); }

// One table row; MOTP as the mean IoU (2D) or in metres (3D).
std::string row(const std::string& name, const eval::MotMetrics& m, bool three_d, bool split_idsw = false) {
  std::ostringstream s;
  s << "| " << name << " | " << (three_d ? metres(m.motp) : pct(m.motp_iou)) << " | " << pct(m.mota) << " | "
    << pct(ratio(m.fp, m.objects)) << " | " << pct(ratio(m.fn, m.objects)) << " | " << m.idsw;
  if (split_idsw) s << " (" << m.idsw_reentry << ")";
  s << " | " << pct(m.idf1) << " |\n";
  return s.str();
}
std::string row2d(const std::string& name, const eval::MotMetrics& m, bool split_idsw = false) {
  return row(name, m, false, split_idsw);
}
std::string row3d(const std::string& name, const eval::MotMetrics& m, bool split_idsw = false) {
  return row(name, m, true, split_idsw);
}
const char* kHead = "| | MOTP | MOTA | FP | FN | ID sw. | IDF1 |\n|---|---|---|---|---|---|---|\n";

eval::MotMetrics subset(const VariantScore& v, const std::function<bool(const SuiteVideo&)>& keep, bool three_d) {
  std::vector<eval::MotMetrics> m;
  for (const SequenceScore& s : v.videos)
    if (keep(s.video)) m.push_back(three_d ? s.d3 : s.d2);
  return eval::overallMetrics(m);
}

}  // namespace

std::string trackingReportMarkdown(const TrackingSuiteResult& r) {
  std::ostringstream s;
  const VariantScore& full = r.full();
  const bool mount_suite = r.suite == "mount-like";
  s << "# Tracking benchmark: suite " << r.suite << ", seed " << r.seed << "\n\n"
    << r.frames << " frames in " << full.videos.size() << " videos ("
    << (mount_suite ? "4 camera mounts, 0.5-1.8 m high and pitched -30 to +15 deg, over a floor that returns no depth; "
                      "the full method as run without options, and with each video's mount given"
                    : "5 KTP situations x 4 robot motions")
    << ", 30 Hz, VGA). "
    << "2D: a match needs IoU >= 0.5, MOTP is the mean IoU (thesis 3.9.1); 3D: a match needs a ground-plane distance "
    << "<= 0.3 m, MOTP in metres. FP and FN are percentages of the ground-truth instances. ID switches in parentheses are "
    << "re-entries (the person had left the ground truth for >= 1 s), as thesis Table 3.5 counts them. "
    << "Median per frame: detection " << r.detect_ms << " ms, tracking " << r.track_ms << " ms. Run time " << int(r.seconds)
    << " s.\n\n";
  s << "## Overall (thesis Table 3.3)\n\n2D:\n\n" << kHead << row2d("full method", full.d2);
  for (const VariantScore& v : r.variants)
    if (v.group == "appearance" || v.group == "motion" || (v.group == "detector" && v.key.empty())) s << row2d(v.name, v.d2);
  s << "\n3D:\n\n" << kHead << row3d("full method", full.d3);
  for (const VariantScore& v : r.variants)
    if (v.group == "appearance" || v.group == "motion" || (v.group == "detector" && v.key.empty())) s << row3d(v.name, v.d3);
  s << "\n### HOTA (TrackEval's definitions, docs/evaluation.md)\n\n"
    << "| | HOTA | DetA | AssA | DetRe | DetPr | AssRe | AssPr | LocA |\n|---|---|---|---|---|---|---|---|---|\n";
  auto hrow = [&](const std::string& name, const eval::HotaMetrics& h) {
    std::ostringstream r;
    r << std::fixed << std::setprecision(1) << "| " << name << " | " << 100 * h.HOTA << " | " << 100 * h.DetA << " | "
      << 100 * h.AssA << " | " << 100 * h.DetRe << " | " << 100 * h.DetPr << " | " << 100 * h.AssRe << " | "
      << 100 * h.AssPr << " | " << 100 * h.LocA << " |\n";
    return r.str();
  };
  s << hrow("full method, 2D (IoU)", full.h2) << hrow("full method, 3D (1 - d / 0.3 m)", full.h3);
  for (const VariantScore& v : r.variants)
    if (v.group == "appearance" || v.group == "motion" || v.group == "reid" ||
        (v.group == "detector" && v.key.empty()))
      s << hrow(v.name + ", 2D", v.h2);
  for (const VariantScore& v : r.variants) {
    if (v.group != "reid") continue;
    const reid::TrackLinkerStats& l = v.linker;
    s << "\n## Re-identification in tracking\n\nThe full method's tracks with and without the track linker "
      << "(new tracks re-identified against recently lost ones; docs/tracking.md). ID switches split into re-entries "
      << "(the person had left the ground truth for >= 1 s) and swaps.\n\n"
      << "| | 2D MOTA | ID sw. | re-entry | swap | IDF1 | 3D MOTA | 3D ID sw. | 3D IDF1 |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const VariantScore* x : {&full, &v})
      s << "| " << (x == &full ? std::string("without re-identification") : v.name) << " | " << pct(x->d2.mota) << " | "
        << x->d2.idsw << " | " << x->d2.idsw_reentry << " | " << x->d2.idsw_swap << " | " << pct(x->d2.idf1) << " | "
        << pct(x->d3.mota) << " | " << x->d3.idsw << " | " << pct(x->d3.idf1) << " |\n";
    s << "\nLinker: " << l.decided << " new tracks decided, " << l.relinked << " relinked (" << l.from_occluded
      << " taking over a still-occluded track), " << l.no_candidate << " without a candidate, " << l.timed_out
      << " given up after hold_time, " << l.held_frames << " track-frames held back. " << r.signatures
      << " usable signatures (median " << r.signature_ms << " ms each), " << r.signature_misses
      << " detections without a usable view.\n";
  }
  std::vector<const VariantScore*> ground;
  for (const VariantScore& v : r.variants)
    if (v.group == "ground") ground.push_back(&v);
  if (!ground.empty()) {
    s << "\n## With the camera's mount given (issue 27)\n\nThe same videos detected with `--camera-height H "
      << "--camera-pitch P` of each video's mount, and with only `--camera-height H` and the tilt from the camera's "
      << "accelerometer (a sensor_msgs/Imu topic; simulated with a 0.5 deg tilt error; docs/detection-ground.md).\n\n"
      << "| | 2D MOTA | 2D recall | FP | ID sw. | IDF1 | 3D MOTA | 3D MOTP |\n|---|---|---|---|---|---|---|---|\n";
    std::vector<const VariantScore*> rows{&full};
    rows.insert(rows.end(), ground.begin(), ground.end());
    for (const VariantScore* x : rows)
      s << "| " << (x == &full ? std::string("without the mount") : x->name) << " | " << pct(x->d2.mota) << " | "
        << pct(x->d2.recall) << " | " << x->d2.fp << " | " << x->d2.idsw << " | " << pct(x->d2.idf1) << " | "
        << pct(x->d3.mota) << " | " << metres(x->d3.motp) << " |\n";
    s << "\n| video | without: 2D MOTA";
    for (std::size_t k = 0; k < ground.size(); ++k) s << " | " << (k == 0 ? "mount given" : "height + IMU") << ": 2D MOTA | 3D MOTA";
    s << " |\n|---|---";
    for (std::size_t k = 0; k < ground.size(); ++k) s << "|---|---";
    s << "|\n";
    for (std::size_t i = 0; i < full.videos.size(); ++i) {
      s << "| " << full.videos[i].video.scenario << " | " << pct(full.videos[i].d2.mota);
      for (const VariantScore* g : ground)
        if (i < g->videos.size()) s << " | " << pct(g->videos[i].d2.mota) << " | " << pct(g->videos[i].d3.mota);
      s << " |\n";
    }
  }
  if (!mount_suite) {
  s << "\n## By video (thesis Table 3.4)\n\n" << kHead;
  for (const char* m : {"still", "translation", "rotation", "arc"})
    s << row2d(m, subset(full, [m](const SuiteVideo& v) { return v.motion == m; }, false));
  s << "\n## By situation, 2D (thesis Table 3.5)\n\n" << kHead;
  for (const char* sit : {"back-and-forth", "random-walk", "side-by-side", "running", "group"})
    s << row2d(sit, subset(full, [sit](const SuiteVideo& v) { return v.situation == sit; }, false), true);
  s << "\n## By situation, 3D (thesis Table 3.6)\n\n" << kHead;
  for (const char* sit : {"back-and-forth", "random-walk", "side-by-side", "running", "group"})
    s << row3d(sit, subset(full, [sit](const SuiteVideo& v) { return v.situation == sit; }, true), true);
  }
  bool any_cs = false;
  for (const VariantScore& v : r.variants) any_cs |= v.group == "color space";
  if (any_cs) {
    s << "\n## Colour spaces (thesis Table 3.7)\n\n" << kHead << row2d("full method (default space)", full.d2);
    for (const VariantScore& v : r.variants)
      if (v.group == "color space") s << row2d(v.name, v.d2);
  }
  std::set<std::string> keys;
  for (const VariantScore& v : r.variants)
    if (!v.key.empty()) keys.insert(v.key);
  if (!keys.empty()) {
    s << "\n## Parameter sweeps (thesis Fig. 3.18, 3.19)\n\nThe full method's own value is marked *.\n";
    for (const std::string& k : keys) {
      s << "\n### " << k << "\n\n| value | 2D MOTP | 2D MOTA | ID sw. | 3D MOTP | 3D MOTA |\n|---|---|---|---|---|---|\n";
      std::vector<std::pair<double, const VariantScore*>> pts;
      for (const VariantScore& v : r.variants)
        if (v.key == k) pts.push_back({v.value, &v});
      std::sort(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.first < b.first; });
      for (auto& [x, v] : pts) {
        std::ostringstream val;
        val << x << (v->name.find("(default)") != std::string::npos ? " *" : "");
        s << "| " << val.str() << " | " << pct(v->d2.motp_iou) << " | " << pct(v->d2.mota) << " | " << v->d2.idsw << " | "
          << metres(v->d3.motp) << " | " << pct(v->d3.mota) << " |\n";
      }
    }
  }
  if (!r.ranges.empty()) {
    s << "\n## 3D MOTP by distance from the sensor (thesis Fig. 3.17)\n\n| range | share of instances | matched | MOTP |\n|---|---|---|---|\n";
    std::size_t total = 0;
    for (const RangeBin& b : r.ranges) total += b.instances;
    for (const RangeBin& b : r.ranges) {
      if (b.instances == 0) continue;
      std::ostringstream range;
      if (b.to > 50) range << ">= " << b.from << " m";
      else range << b.from << "-" << b.to << " m";
      s << "| " << range.str() << " | " << pct(ratio(b.instances, total)) << " | " << pct(ratio(b.matched, b.instances))
        << " | " << metres(b.matched ? b.motp : std::nan("")) << " |\n";
    }
  }
  if (r.stress) {
    const StressResult& st = *r.stress;
    s << "\n## Stress test (thesis 3.9.4)\n\n" << st.sensors << " static cameras at 30 Hz on scenario " << st.scenario
      << "; a random " << pct(st.keep_fraction) << " of their frames is processed (" << st.frames_processed << " of "
      << st.frames_offered << "), fused by one tracker in time-stamp order. 2D on the processed images:\n\n"
      << kHead << row2d("stress test", st.d2)
      << "\nThe thesis reports MOTA 69.3 % with 24 ID switches on the RGB-D People dataset in this setting.\n";
  }
  s << "\n## Per video\n\n| video | 2D MOTP | 2D MOTA | FP | FN | ID sw. | 3D MOTP | 3D MOTA |\n|---|---|---|---|---|---|---|---|\n";
  for (const SequenceScore& v : full.videos)
    s << "| " << v.video.scenario << " | " << pct(v.d2.motp_iou) << " | " << pct(v.d2.mota) << " | " << v.d2.fp << " | "
      << v.d2.fn << " | " << v.d2.idsw << " | " << metres(v.d3.motp) << " | " << pct(v.d3.mota) << " |\n";
  return s.str();
}

void writeTrackingReport(const std::string& dir, const TrackingSuiteResult& r) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir, "cannot create the report folder: " + ec.message());
  writeTextFile((fs::path(dir) / "report.md").string(), trackingReportMarkdown(r));
  // Per-video CSV of the full method.
  std::ostringstream csv;
  csv << "video,situation,motion,frames,mota_2d,motp_iou_2d,fp_2d,fn_2d,idsw_2d,idf1_2d,mota_3d,motp_3d,idsw_3d\n";
  for (const SequenceScore& v : r.full().videos)
    csv << v.video.scenario << "," << v.video.situation << "," << v.video.motion << "," << v.frames << "," << v.d2.mota << ","
        << v.d2.motp_iou << "," << v.d2.fp << "," << v.d2.fn << "," << v.d2.idsw << "," << v.d2.idf1 << "," << v.d3.mota << ","
        << v.d3.motp << "," << v.d3.idsw << "\n";
  writeTextFile((fs::path(dir) / "videos.csv").string(), csv.str());
  // Sweep plots (Fig. 3.18): MOTA and MOTP in %, ID switches on a second axis.
  std::set<std::string> keys;
  for (const VariantScore& v : r.variants)
    if (!v.key.empty()) keys.insert(v.key);
  for (const std::string& k : keys) {
    std::vector<double> x, mota, motp, idsw;
    std::vector<std::pair<double, const VariantScore*>> pts;
    for (const VariantScore& v : r.variants)
      if (v.key == k) pts.push_back({v.value, &v});
    std::sort(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.first < b.first; });
    for (auto& [value, v] : pts) {
      x.push_back(value);
      mota.push_back(100 * v->d2.mota);
      motp.push_back(100 * v->d2.motp_iou);
      idsw.push_back(double(v->d2.idsw));
    }
    std::string file = k;
    std::replace(file.begin(), file.end(), '.', '_');
    std::replace(file.begin(), file.end(), ' ', '_');
    plotLines((fs::path(dir) / ("sweep_" + file + ".png")).string(), k, "value of " + k, "MOTA, MOTP [%]",
              {{"MOTA %", x, mota, false}, {"MOTP %", x, motp, false}, {"ID switches", x, idsw, true}}, "ID switches");
  }
  if (!r.ranges.empty()) {
    std::vector<double> x, motp, share;
    std::size_t total = 0;
    for (const RangeBin& b : r.ranges) total += b.instances;
    for (const RangeBin& b : r.ranges) {
      if (!b.instances) continue;
      x.push_back(b.to > 50 ? b.from + 0.5 : 0.5 * (b.from + b.to));
      motp.push_back(b.matched ? 100 * b.motp : 0.0);
      share.push_back(100.0 * double(b.instances) / double(total));
    }
    plotLines((fs::path(dir) / "motp_by_distance.png").string(), "3D MOTP by distance from the sensor", "distance [m]",
              "MOTP [cm], share of instances [%]", {{"MOTP [cm]", x, motp, false}, {"instances %", x, share, false}});
  }
}

}  // namespace rgbd_people::suites
