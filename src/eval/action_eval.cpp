// Online action detection scores: frame accuracy and segment precision / recall / F1 (temporal IoU).
#include "rgbd_people/eval/action_eval.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "rgbd_people/core/error.h"

namespace rgbd_people::eval {
namespace {

void check(const std::vector<LabelledInterval>& intervals, int classes, const std::string& stream,
           const char* what) {
  for (const LabelledInterval& i : intervals) {
    if (i.label < 0 || i.label >= classes)
      throw Error(stream, std::string(what) + " segment label " + std::to_string(i.label) + " outside 0.." +
                              std::to_string(classes - 1));
    if (i.end < i.start)
      throw Error(stream, std::string(what) + " segment ends (" + std::to_string(i.end) + ") before it starts (" +
                              std::to_string(i.start) + ")");
  }
}

double ratio(std::size_t a, std::size_t b) { return b == 0 ? 0.0 : double(a) / double(b); }
double f1of(double p, double r) { return p + r > 0 ? 2 * p * r / (p + r) : 0.0; }

}  // namespace

double temporalIoU(const LabelledInterval& a, const LabelledInterval& b) {
  if (a.end < a.start || b.end < b.start) return 0.0;
  const std::int64_t lo = std::max(a.start, b.start), hi = std::min(a.end, b.end);
  if (hi < lo) return 0.0;
  const double inter = double(hi - lo + 1);
  const double uni = double(a.end - a.start + 1) + double(b.end - b.start + 1) - inter;
  return inter / uni;
}

std::vector<int> frameLabels(const std::vector<std::int64_t>& frames, const std::vector<LabelledInterval>& intervals) {
  // Later-starting intervals win: apply in order of start (stable for equal starts: later in the list wins).
  std::vector<std::size_t> order(intervals.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return intervals[x].start < intervals[y].start; });
  std::vector<int> out(frames.size(), -1);
  for (std::size_t k = 0; k < frames.size(); ++k)
    for (std::size_t i : order)
      if (frames[k] >= intervals[i].start && frames[k] <= intervals[i].end) out[k] = intervals[i].label;
  return out;
}

ActionDetectionAccumulator::ActionDetectionAccumulator(int classes, double min_iou)
    : classes_(classes), min_iou_(min_iou) {
  if (classes < 1) throw Error("action eval", "classes must be >= 1 (got " + std::to_string(classes) + ")");
  if (!std::isfinite(min_iou) || min_iou <= 0 || min_iou > 1)
    throw Error("action eval", "min_iou must lie in (0, 1]");
  s_.per_class.resize(std::size_t(classes));
}

void ActionDetectionAccumulator::add(const std::vector<std::int64_t>& frames,
                                     const std::vector<LabelledInterval>& truth,
                                     const std::vector<LabelledInterval>& detected, const std::string& stream) {
  check(truth, classes_, stream, "true");
  check(detected, classes_, stream, "detected");
  // Frames.
  const std::vector<int> t = frameLabels(frames, truth), d = frameLabels(frames, detected);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    ++s_.frames;
    const bool ok = t[k] == d[k];
    if (ok) ++s_.correct_frames;
    if (t[k] < 0) {
      ++s_.no_action_frames;
      if (ok) ++s_.no_action_correct;
    } else {
      ++s_.per_class[std::size_t(t[k])].truth_frames;
      if (ok) ++s_.per_class[std::size_t(t[k])].correct_frames;
    }
  }
  // Segments: greedy one-to-one by decreasing IoU.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < truth.size(); ++i)
    for (std::size_t j = 0; j < detected.size(); ++j) {
      if (truth[i].label != detected[j].label) continue;
      const double iou = temporalIoU(truth[i], detected[j]);
      if (iou >= min_iou_) pairs.emplace_back(iou, i, j);
    }
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
    if (std::get<1>(a) != std::get<1>(b)) return std::get<1>(a) < std::get<1>(b);
    return std::get<2>(a) < std::get<2>(b);
  });
  std::vector<char> tused(truth.size(), 0), dused(detected.size(), 0);
  for (const auto& [iou, i, j] : pairs) {
    (void)iou;
    if (tused[i] || dused[j]) continue;
    tused[i] = dused[j] = 1;
    ++s_.per_class[std::size_t(truth[i].label)].matched;
  }
  for (const LabelledInterval& i : truth) ++s_.per_class[std::size_t(i.label)].truths;
  for (const LabelledInterval& j : detected) ++s_.per_class[std::size_t(j.label)].detections;
}

ActionDetectionScores ActionDetectionAccumulator::scores() const {
  ActionDetectionScores s = s_;
  s.frame_accuracy = ratio(s.correct_frames, s.frames);
  s.truths = s.detections = s.matched = 0;
  double f1sum = 0;
  int counted = 0;
  for (ClassDetectionScores& c : s.per_class) {
    c.precision = ratio(c.matched, c.detections);
    c.recall = ratio(c.matched, c.truths);
    c.f1 = f1of(c.precision, c.recall);
    s.truths += c.truths;
    s.detections += c.detections;
    s.matched += c.matched;
    if (c.truths + c.detections > 0) {
      f1sum += c.f1;
      ++counted;
    }
  }
  s.precision = ratio(s.matched, s.detections);
  s.recall = ratio(s.matched, s.truths);
  s.f1 = f1of(s.precision, s.recall);
  s.macro_f1 = counted > 0 ? f1sum / counted : 0.0;
  return s;
}

ActionDetectionScores scoreActionDetection(const std::vector<std::int64_t>& frames,
                                           const std::vector<LabelledInterval>& truth,
                                           const std::vector<LabelledInterval>& detected, int classes,
                                           double min_iou) {
  ActionDetectionAccumulator acc(classes, min_iou);
  acc.add(frames, truth, detected);
  return acc.scores();
}

}  // namespace rgbd_people::eval
