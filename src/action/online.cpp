// Online action detection: sliding-window clip classification, segments with a no-action outcome,
// short-segment absorption, training windows and leave-one-person-out detection. docs/actions.md.
#include "rgbd_people/action/online.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <map>
#include <set>

#include <opencv2/core.hpp>

#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::action {
namespace {

constexpr double kEps = 1e-9;
const char* const kSource = "online action";

double duration(double start, double end) { return end - start; }

}  // namespace

OnlineActionDetector::OnlineActionDetector(std::shared_ptr<const ClipClassifier> classifier,
                                           const ActionOptions& options, int no_action_class)
    : classifier_(std::move(classifier)), options_(options), no_action_(no_action_class) {
  if (!classifier_) throw Error(kSource, "no classifier");
  options_.validate();
  if (no_action_class < -1 || no_action_class >= classifier_->classes())
    throw Error(kSource, "no-action class " + std::to_string(no_action_class) + " outside -1.." +
                             std::to_string(classifier_->classes() - 1));
}

std::vector<DetectedAction> OnlineActionDetector::push(const cv::Mat& descriptor, double stamp, std::int64_t frame) {
  if (descriptor.rows != 1 || descriptor.cols < 1 || descriptor.type() != CV_32F)
    throw Error(kSource, "frame " + std::to_string(frame) + ": the descriptor must be one CV_32F row");
  if (width_ >= 0 && descriptor.cols != width_)
    throw Error(kSource, "frame " + std::to_string(frame) + ": descriptor width " + std::to_string(descriptor.cols) +
                             " differs from the stream's " + std::to_string(width_));
  if (!cv::checkRange(descriptor, true))
    throw Error(kSource, "frame " + std::to_string(frame) + ": descriptor holds NaN or Inf");
  if (!std::isfinite(stamp)) throw Error(kSource, "frame " + std::to_string(frame) + ": stamp is not finite");
  if (started_ && stamp <= last_stamp_)
    throw Error(kSource, "frame " + std::to_string(frame) + ": stamp " + std::to_string(stamp) +
                             " does not increase (previous " + std::to_string(last_stamp_) + ")");
  std::vector<DetectedAction> out;
  if (started_ && stamp - last_stamp_ > options_.window_s) out = flush();  // a gap: a new stream
  width_ = descriptor.cols;
  if (!started_) {
    started_ = true;
    first_stamp_ = stamp;
    next_decision_ = stamp + options_.window_s;
  }
  rows_.push_back(descriptor.clone());
  row_stamps_.push_back(stamp);
  history_.emplace_back(stamp, frame);
  last_stamp_ = stamp;
  while (!row_stamps_.empty() && row_stamps_.front() < stamp - options_.window_s - kEps) {
    rows_.pop_front();
    row_stamps_.pop_front();
  }
  if (stamp >= next_decision_ - kEps) {
    decide(stamp);
    while (next_decision_ <= stamp + kEps) next_decision_ += options_.window_step_s;
  }
  std::vector<DetectedAction> settled = settle(false);
  out.insert(out.end(), settled.begin(), settled.end());
  return out;
}

void OnlineActionDetector::decide(double now) {
  ClipFeatures clip;
  clip.frames.create(int(rows_.size()), width_, CV_32F);
  for (std::size_t i = 0; i < rows_.size(); ++i) rows_[i].copyTo(clip.frames.row(int(i)));
  clip.stamps.assign(row_stamps_.begin(), row_stamps_.end());
  clip.name = "online window";
  WindowDecision d;
  d.stamp = now;
  d.centre = 0.5 * (row_stamps_.front() + now);
  d.frames = int(rows_.size());
  double score = 0;
  std::vector<double> scores;
  d.predicted = classifier_->predict(clip, &score, &scores);
  d.score = std::isfinite(score) ? score : 0.0;
  if (options_.smooth_windows > 1 && !scores.empty()) {
    for (double& v : scores)
      if (!std::isfinite(v)) v = 0.0;
    recent_.emplace_back(scores, d.centre);
    while (int(recent_.size()) > options_.smooth_windows) recent_.pop_front();
    std::vector<double> mean(scores.size(), 0.0);
    double centre = 0;
    for (const auto& [s, c] : recent_) {
      for (std::size_t k = 0; k < mean.size() && k < s.size(); ++k) mean[k] += s[k] / double(recent_.size());
      centre += c / double(recent_.size());
    }
    d.predicted = int(std::max_element(mean.begin(), mean.end()) - mean.begin());
    d.score = mean[std::size_t(d.predicted)];
    // Decisions keep their time order: the mean centre never goes back before the previous one.
    d.centre = decisions_.empty() ? centre : std::max(centre, decisions_.back().centre + kEps);
  }
  d.label = (d.predicted < 0 || d.predicted == no_action_ || d.score < options_.min_score) ? -1 : d.predicted;
  last_decision_stamp_ = now;
  addDecision(d);
}

void OnlineActionDetector::addDecision(const WindowDecision& d) {
  decisions_.push_back(d);
  if (!runs_.empty() && runs_.back().label == d.label) {
    Run& r = runs_.back();
    r.end = d.centre;
    r.score_sum += d.score;
    ++r.windows;
    return;
  }
  Run r;
  r.label = d.label;
  r.start = first_stamp_;
  if (!runs_.empty()) {
    Run& last = runs_.back();
    const double boundary = 0.5 * (last.end + d.centre);
    last.end = boundary;
    last.closed = true;
    r.start = boundary;
  }
  r.end = d.centre;
  r.score_sum = d.score;
  r.windows = 1;
  runs_.push_back(r);
}

DetectedAction OnlineActionDetector::toSegment(const Run& r, bool last) const {
  DetectedAction s;
  s.label = r.label;
  s.start = r.start;
  s.end = r.end;
  s.windows = r.windows;
  s.score = r.windows > 0 ? r.score_sum / r.windows : 0.0;
  for (const auto& [stamp, frame] : history_) {
    const bool inside = stamp >= r.start - kEps && (last ? stamp <= r.end + kEps : stamp < r.end - kEps);
    if (!inside) continue;
    if (s.start_frame < 0) s.start_frame = frame;
    s.end_frame = frame;
  }
  return s;
}

std::vector<DetectedAction> OnlineActionDetector::settle(bool final) {
  const double min_len = options_.min_segment_s;
  // Absorb closed short runs (their successor exists).
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      Run& r = runs_[i];
      const bool has_next = i + 1 < runs_.size();
      if (!r.closed || duration(r.start, r.end) >= min_len) continue;
      if (!has_next) {
        // Only at the end of the stream: the last run goes to its predecessor.
        if (i == 0) continue;
        runs_[i - 1].end = r.end;
        runs_.erase(runs_.begin() + long(i));
      } else if (i == 0) {
        runs_[1].start = r.start;
        runs_.erase(runs_.begin());
      } else if (runs_[i - 1].label == runs_[i + 1].label) {
        Run& prev = runs_[i - 1];
        const Run& next = runs_[i + 1];
        prev.end = next.end;
        prev.score_sum += next.score_sum;
        prev.windows += next.windows;
        prev.closed = next.closed;
        runs_.erase(runs_.begin() + long(i), runs_.begin() + long(i) + 2);
      } else {
        const double mid = 0.5 * (r.start + r.end);
        runs_[i - 1].end = mid;
        runs_[i + 1].start = mid;
        runs_.erase(runs_.begin() + long(i));
      }
      changed = true;
      break;
    }
  }
  // Emit the runs nothing can change any more, in time order.
  std::vector<DetectedAction> out;
  while (!runs_.empty()) {
    const Run& r = runs_.front();
    const bool done =
        final || (r.closed && runs_.size() > 1 && duration(runs_[1].start, runs_[1].end) >= min_len);
    if (!done) break;
    if (r.label >= 0) {
      DetectedAction s = toSegment(r, final && runs_.size() == 1);
      if (s.start_frame >= 0) out.push_back(s);
    }
    runs_.erase(runs_.begin());
    const double keep_from = runs_.empty() ? last_stamp_ + 1.0 : runs_.front().start;
    while (!history_.empty() && history_.front().first < keep_from - kEps) history_.pop_front();
  }
  return out;
}

std::vector<DetectedAction> OnlineActionDetector::flush() {
  if (!started_) return {};
  if (decisions_.empty() || runs_.empty() || last_decision_stamp_ < last_stamp_ - kEps) decide(last_stamp_);
  if (!runs_.empty()) {
    runs_.back().end = last_stamp_;
    runs_.back().closed = true;
  }
  std::vector<DetectedAction> out = settle(true);
  rows_.clear();
  row_stamps_.clear();
  history_.clear();
  runs_.clear();
  recent_.clear();
  started_ = false;
  return out;
}

std::vector<DetectedAction> detectActions(std::shared_ptr<const ClipClassifier> classifier,
                                          const ActionOptions& options, int no_action_class,
                                          const cv::Mat& frames, const std::vector<double>& stamps,
                                          const std::vector<std::int64_t>& frame_numbers) {
  if (std::size_t(frames.rows) != stamps.size() || stamps.size() != frame_numbers.size())
    throw Error(kSource, "frames, stamps and frame numbers differ in count (" + std::to_string(frames.rows) + ", " +
                             std::to_string(stamps.size()) + ", " + std::to_string(frame_numbers.size()) + ")");
  OnlineActionDetector detector(std::move(classifier), options, no_action_class);
  std::vector<DetectedAction> out;
  for (int i = 0; i < frames.rows; ++i) {
    std::vector<DetectedAction> s = detector.push(frames.row(i), stamps[std::size_t(i)], frame_numbers[std::size_t(i)]);
    out.insert(out.end(), s.begin(), s.end());
  }
  std::vector<DetectedAction> s = detector.flush();
  out.insert(out.end(), s.begin(), s.end());
  return out;
}

// ---- labelled streams ------------------------------------------------------------------------

namespace {

void checkStream(const ActionStream& s) {
  const std::string src = s.name.empty() ? "action stream" : s.name;
  if (s.frames.rows < 1 || s.frames.type() != CV_32F) throw Error(src, "stream has no CV_32F frame descriptors");
  if (std::size_t(s.frames.rows) != s.stamps.size() || s.stamps.size() != s.frame_numbers.size())
    throw Error(src, "frames, stamps and frame numbers differ in count");
  for (std::size_t i = 1; i < s.stamps.size(); ++i)
    if (!(s.stamps[i] > s.stamps[i - 1])) throw Error(src, "stamps do not increase at frame " + std::to_string(i));
}

}  // namespace

std::vector<int> streamFrameLabels(const ActionStream& stream) {
  std::vector<std::size_t> order(stream.truth.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return stream.truth[a].start < stream.truth[b].start; });
  std::vector<int> out(stream.frame_numbers.size(), -1);
  for (std::size_t k = 0; k < out.size(); ++k)
    for (std::size_t i : order) {
      const StreamInterval& t = stream.truth[i];
      if (stream.frame_numbers[k] >= t.start && stream.frame_numbers[k] <= t.end) out[k] = t.label;
    }
  return out;
}

std::vector<ClipFeatures> windowTrainingClips(const ActionStream& stream, const ActionOptions& options,
                                              int no_action_class, double step_s) {
  checkStream(stream);
  if (!std::isfinite(step_s) || step_s <= 0) throw Error(stream.name, "training window step must be > 0");
  const std::vector<int> labels = streamFrameLabels(stream);
  const std::vector<double>& t = stream.stamps;
  std::vector<ClipFeatures> out;
  auto make = [&](std::size_t a, std::size_t b) {  // frames [a, b]
    const double centre = 0.5 * (t[a] + t[b]);
    std::size_t c = a;
    for (std::size_t k = a; k <= b; ++k)
      if (std::abs(t[k] - centre) < std::abs(t[c] - centre)) c = k;
    const int label = labels[c];
    std::size_t same = 0;
    for (std::size_t k = a; k <= b; ++k) same += labels[k] == label;
    if (2 * same < b - a + 1) return;
    const int cls = label >= 0 ? label : no_action_class;
    if (cls < 0) return;
    ClipFeatures clip;
    clip.frames = stream.frames.rowRange(int(a), int(b) + 1).clone();
    clip.stamps.assign(t.begin() + long(a), t.begin() + long(b) + 1);
    clip.label = cls;
    clip.subject = stream.subject;
    clip.name = stream.name + " @" + std::to_string(stream.frame_numbers[b]);
    out.push_back(std::move(clip));
  };
  if (t.back() - t.front() < options.window_s) {
    make(0, t.size() - 1);
    return out;
  }
  std::size_t a = 0, b = 0;
  for (double end = t.front() + options.window_s; end <= t.back() + kEps; end += step_s) {
    while (b + 1 < t.size() && t[b + 1] <= end + kEps) ++b;
    while (a < b && t[a] < t[b] - options.window_s - kEps) ++a;
    make(a, b);
  }
  return out;
}

namespace {

cv::Mat describeChecked(const SkeletonDescriber& describe, const std::vector<Skeleton>& skeletons,
                        const std::string& source) {
  cv::Mat rows = describe(skeletons);
  if (rows.rows != int(skeletons.size()) || rows.type() != CV_32F)
    throw Error(source, "the skeleton descriptor gave " + std::to_string(rows.rows) + " rows for " +
                            std::to_string(skeletons.size()) + " skeletons");
  return rows;
}

}  // namespace

cv::Mat relativeJointDescriptors(const std::vector<Skeleton>& skeletons, double standard_height) {
  cv::Mat out(int(skeletons.size()), 60, CV_32F, cv::Scalar(0));
  std::vector<double> lengths;
  std::vector<Skeleton> k20;
  k20.reserve(skeletons.size());
  using J = KinectJoint;
  auto at = [](const Skeleton& s, J j) { return s[j].position; };
  for (const Skeleton& s : skeletons) {
    k20.push_back(s.jointSet() == JointSet::Kinect20 ? s : s.toJointSet(JointSet::Kinect20));
    const Skeleton& q = k20.back();
    if (q.trackedCount() == 0 || !q.finite()) continue;
    const double up = (at(q, J::Spine) - at(q, J::HipCenter)).norm() + (at(q, J::ShoulderCenter) - at(q, J::Spine)).norm() +
                      (at(q, J::Head) - at(q, J::ShoulderCenter)).norm();
    auto leg = [&](J hip, J knee, J ankle, J foot) {
      return (at(q, knee) - at(q, hip)).norm() + (at(q, ankle) - at(q, knee)).norm() + (at(q, foot) - at(q, ankle)).norm();
    };
    const double down = 0.5 * (leg(J::HipLeft, J::KneeLeft, J::AnkleLeft, J::FootLeft) +
                               leg(J::HipRight, J::KneeRight, J::AnkleRight, J::FootRight));
    if (std::isfinite(up + down) && up + down > 0.1) lengths.push_back(up + down);
  }
  double scale = 1.0;
  if (!lengths.empty()) {
    std::nth_element(lengths.begin(), lengths.begin() + long(lengths.size() / 2), lengths.end());
    scale = standard_height / lengths[lengths.size() / 2];
  }
  for (std::size_t i = 0; i < k20.size(); ++i) {
    const Skeleton& q = k20[i];
    if (!q.finite()) continue;
    const Eigen::Vector3d root = q[J::HipCenter].position;
    for (std::size_t j = 0; j < 20; ++j)
      for (int c = 0; c < 3; ++c) out.at<float>(int(i), int(3 * j) + c) = float((q[j].position[c] - root[c]) * scale);
  }
  return out;
}

cv::Mat rawJointRows(const std::vector<Skeleton>& skeletons) {
  cv::Mat out(int(skeletons.size()), 60, CV_32F, cv::Scalar(0));
  for (std::size_t i = 0; i < skeletons.size(); ++i) {
    const Skeleton q = skeletons[i].jointSet() == JointSet::Kinect20 ? skeletons[i]
                                                                      : skeletons[i].toJointSet(JointSet::Kinect20);
    for (std::size_t j = 0; j < 20; ++j)
      for (int c = 0; c < 3; ++c) out.at<float>(int(i), int(3 * j) + c) = float(q[j].position[c]);
  }
  return out;
}

std::vector<Skeleton> rowsToSkeletons(const ClipFeatures& clip) {
  if (clip.frames.cols != 60 || clip.frames.type() != CV_32F)
    throw Error(clip.name.empty() ? "action" : clip.name, "raw joint rows must be 60 CV_32F columns");
  std::vector<Skeleton> out;
  for (int r = 0; r < clip.frames.rows; ++r) {
    Skeleton s(JointSet::Kinect20);
    for (std::size_t j = 0; j < 20; ++j) {
      for (int c = 0; c < 3; ++c) s[j].position[c] = clip.frames.at<float>(r, int(3 * j) + c);
      s[j].state = JointState::Tracked;
    }
    s.stamp = std::size_t(r) < clip.stamps.size() ? clip.stamps[std::size_t(r)] : r / 30.0;
    out.push_back(std::move(s));
  }
  return out;
}

namespace {

class SkeletonWindowClassifier : public ClipClassifier {
 public:
  SkeletonWindowClassifier(std::string method, ActionOptions options, std::unique_ptr<ClipClassifier> inner)
      : method_(std::move(method)), options_(std::move(options)), inner_(std::move(inner)) {}
  int predict(const ClipFeatures& clip, double* score, std::vector<double>* scores) const override {
    return inner_->predict(describe(clip, method_, options_), score, scores);
  }
  int classes() const override { return inner_->classes(); }
  static ClipFeatures describe(const ClipFeatures& raw, const std::string& method, const ActionOptions& options) {
    ClipFeatures c = skeletonClipFeatures(rowsToSkeletons(raw), method, options, raw.name.empty() ? "window" : raw.name);
    c.label = raw.label;
    c.subject = raw.subject;
    c.sequence = raw.sequence;
    return c;
  }

 private:
  std::string method_;
  ActionOptions options_;
  std::unique_ptr<ClipClassifier> inner_;
};

}  // namespace

std::shared_ptr<const ClipClassifier> trainSkeletonWindowClassifier(const std::vector<ClipFeatures>& raw_clips,
                                                                    int classes, const std::string& method,
                                                                    const ActionOptions& options) {
  // The clip-level method's own settings (body_classifier, body_pca_variance, z-scoring, frames 1).
  const ActionOptions o = skeletonMethodOptions(options, method);
  std::vector<ClipFeatures> described;
  described.reserve(raw_clips.size());
  for (const ClipFeatures& c : raw_clips) described.push_back(SkeletonWindowClassifier::describe(c, method, o));
  return std::make_shared<SkeletonWindowClassifier>(method, o, trainClipClassifier(described, classes, o));
}

void describeStream(ActionStream& stream, const SkeletonDescriber& describe, const std::vector<Skeleton>& skeletons,
                    const std::string& source) {
  stream.frames = describeChecked(describe, skeletons, source);
  checkStream(stream);
}

std::vector<StreamDetections> detectLeaveOnePersonOut(
    const std::vector<ActionStream>& streams, int classes, int no_action_class, const ActionOptions& options,
    double train_step_s, const std::function<void(std::size_t, std::size_t)>& progress,
    const ClassifierTrainer& trainer) {
  std::set<int> subjects;
  for (const ActionStream& s : streams) subjects.insert(s.subject);
  if (subjects.size() < 2)
    throw Error("action", "leave-one-person-out needs streams of at least two subjects (got " +
                              std::to_string(subjects.size()) + ")");
  std::vector<std::vector<ClipFeatures>> clips(streams.size());
  for (std::size_t i = 0; i < streams.size(); ++i)
    clips[i] = windowTrainingClips(streams[i], options, no_action_class, train_step_s);
  std::vector<StreamDetections> out;
  std::size_t done = 0;
  for (int subject : subjects) {
    std::vector<ClipFeatures> train;
    for (std::size_t i = 0; i < streams.size(); ++i)
      if (streams[i].subject != subject) train.insert(train.end(), clips[i].begin(), clips[i].end());
    if (train.empty()) throw Error("action", "no training windows without subject " + std::to_string(subject));
    std::shared_ptr<const ClipClassifier> classifier =
        trainer ? trainer(train, classes) : std::shared_ptr<const ClipClassifier>(trainClipClassifier(train, classes, options));
    for (std::size_t i = 0; i < streams.size(); ++i) {
      if (streams[i].subject != subject) continue;
      StreamDetections d;
      d.stream = i;
      d.detected = detectActions(classifier, options, no_action_class, streams[i].frames, streams[i].stamps,
                                 streams[i].frame_numbers);
      out.push_back(std::move(d));
    }
    if (progress) progress(++done, subjects.size());
  }
  std::sort(out.begin(), out.end(), [](const StreamDetections& a, const StreamDetections& b) { return a.stream < b.stream; });
  return out;
}

OnlineMethod onlineMethod(const std::string& method, const ActionOptions& options) {
  OnlineMethod m;
  if (method == "joints") {
    const double h = options.standard_height;
    m.describe = [h](const std::vector<Skeleton>& s) { return relativeJointDescriptors(s, h); };
  } else if (isSkeletonMethod(method) && isClipLevelMethod(method)) {
    m.describe = [](const std::vector<Skeleton>& s) { return rawJointRows(s); };
    m.train = [method, options](const std::vector<ClipFeatures>& clips, int classes) {
      return trainSkeletonWindowClassifier(clips, classes, method, options);
    };
  } else if (isSkeletonMethod(method)) {
    m.describe = [method, options](const std::vector<Skeleton>& s) {
      return skeletonClipFeatures(s, method, options, "stream").frames;
    };
  } else {
    std::string names = "joints";
    for (const std::string& n : skeletonMethods()) names += ", " + n;
    throw Error("action", "unknown skeleton method '" + method + "' for online detection (known: " + names + ")");
  }
  return m;
}

std::shared_ptr<const ClipClassifier> trainOnlineClassifier(const std::vector<ActionStream>& streams, int classes,
                                                            int no_action_class, const OnlineMethod& method,
                                                            const ActionOptions& options, double step_s,
                                                            const std::string& source, std::size_t* windows) {
  std::vector<ClipFeatures> clips;
  for (const ActionStream& s : streams) {
    std::vector<ClipFeatures> c = windowTrainingClips(s, options, no_action_class, step_s);
    clips.insert(clips.end(), c.begin(), c.end());
  }
  if (clips.empty()) throw Error(source, "no training windows");
  if (windows) *windows = clips.size();
  return method.train ? method.train(clips, classes)
                      : std::shared_ptr<const ClipClassifier>(trainClipClassifier(clips, classes, options));
}

}  // namespace rgbd_people::action
