// Re-identification scores (thesis 4.1.8-4.1.9): CMC, rank-1 and nAUC computed per subject and
// averaged over subjects, multi-frame voting per probe sequence, and the CMC plot.
#include "rgbd_people/eval/reid_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"

namespace rgbd_people::eval {

int voteSequence(const std::vector<const ReidProbe*>& frames) {
  struct Tally {
    int votes = 0;
    double distance = 0.0;
  };
  std::map<int, Tally> tally;
  for (const ReidProbe* f : frames) {
    if (!f || f->ranking.empty()) continue;
    Tally& t = tally[f->ranking.front()];
    ++t.votes;
    if (!f->distances.empty()) t.distance += f->distances.front();
  }
  int best = -1;
  Tally best_tally;
  for (const auto& [id, t] : tally) {  // increasing id: a full tie keeps the lower one
    if (best < 0 || t.votes > best_tally.votes || (t.votes == best_tally.votes && t.distance < best_tally.distance)) {
      best = id;
      best_tally = t;
    }
  }
  return best;
}

ReidScores scoreReid(const std::vector<ReidProbe>& probes, const std::vector<int>& gallery_subjects) {
  std::vector<int> subjects = gallery_subjects;
  std::sort(subjects.begin(), subjects.end());
  subjects.erase(std::unique(subjects.begin(), subjects.end()), subjects.end());
  if (subjects.empty()) throw Error("reid_eval", "the gallery has no subjects");
  const std::size_t n = subjects.size();

  // Per probe subject: how many of its frames have the truth at each rank (0-based; n = not ranked).
  struct PerSubject {
    std::vector<std::size_t> at_rank;
    std::size_t frames = 0;
    double rank_sum = 0.0;
  };
  std::map<int, PerSubject> per;
  std::map<std::pair<int, int>, std::vector<const ReidProbe*>> sequences;  // (truth, sequence)
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const ReidProbe& p = probes[i];
    if (!std::binary_search(subjects.begin(), subjects.end(), p.truth))
      throw Error("reid_eval", "probe " + std::to_string(i) + ": subject " + std::to_string(p.truth) +
                                   " is not in the gallery");
    const auto it = std::find(p.ranking.begin(), p.ranking.end(), p.truth);
    const std::size_t rank = it == p.ranking.end() ? n : std::min(n, std::size_t(it - p.ranking.begin()));
    PerSubject& s = per[p.truth];
    if (s.at_rank.empty()) s.at_rank.assign(n + 1, 0);
    ++s.at_rank[rank];
    ++s.frames;
    s.rank_sum += double(rank + 1);
    sequences[{p.truth, p.sequence}].push_back(&p);
  }

  ReidScores out;
  out.probes = probes.size();
  out.sequences = sequences.size();
  out.cmc.assign(n, 0.0);
  if (per.empty()) return out;
  for (const auto& [id, s] : per) {
    std::size_t hits = 0;
    for (std::size_t k = 0; k < n; ++k) {
      hits += s.at_rank[k];
      out.cmc[k] += double(hits) / double(s.frames);
    }
    out.rank1_per_subject[id] = double(s.at_rank[0]) / double(s.frames);
    out.mean_rank_per_subject[id] = s.rank_sum / double(s.frames);
  }
  for (double& c : out.cmc) c /= double(per.size());
  out.rank1 = out.cmc[0];
  double area = 0.0;
  for (double c : out.cmc) area += c;
  out.nauc = area / double(n);

  std::map<int, std::pair<std::size_t, std::size_t>> votes;  // truth -> (right, sequences)
  for (const auto& [key, frames] : sequences) {
    auto& v = votes[key.first];
    ++v.second;
    if (voteSequence(frames) == key.first) ++v.first;
  }
  double multi = 0.0;
  for (const auto& [id, v] : votes) {
    const double share = double(v.first) / double(v.second);
    out.rank1_multi_per_subject[id] = share;
    multi += share;
  }
  out.rank1_multi = multi / double(votes.size());
  return out;
}

namespace {

// Distinct colours for the curves (BGR), cycled.
cv::Scalar curveColour(std::size_t k) {
  static const cv::Scalar palette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
                                       {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127},
                                       {34, 189, 188},  {207, 190, 23}};
  return palette[k % (sizeof palette / sizeof palette[0])];
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

void writeCmcPlot(const std::string& path, const std::vector<std::pair<std::string, std::vector<double>>>& curves,
                  const std::string& title) {
  const int width = 800, height = 560, left = 70, right = 30, top = 45, bottom = 60;
  const int W = width - left - right, H = height - top - bottom;
  std::size_t ranks = 1;
  for (const auto& c : curves) ranks = std::max(ranks, c.second.size());
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const double x0 = 1.0, x1 = ranks > 1 ? double(ranks) : 2.0;
  auto px = [&](double rank) { return left + int(std::lround((rank - x0) / (x1 - x0) * W)); };
  auto py = [&](double rate) { return top + H - int(std::lround(rate * H)); };
  const cv::Scalar black(0, 0, 0), grey(220, 220, 220);
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  // Grid and ticks: rates every 10 %, ranks at about ten steps.
  for (int k = 0; k <= 10; ++k) {
    const int y = py(k / 10.0);
    cv::line(img, {left, y}, {left + W, y}, grey, 1);
    cv::putText(img, std::to_string(k * 10), {left - 35, y + 5}, font, 0.45, black, 1, cv::LINE_AA);
  }
  const double step = std::max(1.0, std::ceil((x1 - x0) / 10.0));
  for (double r = x0; r <= x1 + 1e-9; r += step) {
    const int x = px(r);
    cv::line(img, {x, top}, {x, top + H}, grey, 1);
    cv::putText(img, number(r), {x - 8, top + H + 20}, font, 0.45, black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {left, top}, {left + W, top + H}, black, 1);
  cv::putText(img, title, {left + 150, 24}, font, 0.6, black, 1, cv::LINE_AA);
  cv::putText(img, "rank", {left + W / 2 - 20, height - 15}, font, 0.5, black, 1, cv::LINE_AA);
  cv::putText(img, "recognition rate (%)", {8, top - 12}, font, 0.45, black, 1, cv::LINE_AA);
  int legend_y = top + H - 12 - 18 * int(curves.size() > 0 ? curves.size() - 1 : 0);
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const cv::Scalar c = curveColour(k);
    const std::vector<double>& cmc = curves[k].second;
    cv::Point prev(-1, -1);
    for (std::size_t i = 0; i < cmc.size(); ++i) {
      if (!std::isfinite(cmc[i])) {
        prev = {-1, -1};
        continue;
      }
      const cv::Point p(px(double(i + 1)), py(std::clamp(cmc[i], 0.0, 1.0)));
      if (prev.x >= 0) cv::line(img, prev, p, c, 2, cv::LINE_AA);
      if (cmc.size() <= 40) cv::circle(img, p, 3, c, cv::FILLED, cv::LINE_AA);
      prev = p;
    }
    cv::line(img, {left + W - 230, legend_y - 4}, {left + W - 205, legend_y - 4}, c, 2, cv::LINE_AA);
    cv::putText(img, curves[k].first, {left + W - 198, legend_y}, font, 0.45, black, 1, cv::LINE_AA);
    legend_y += 18;
  }
  AtomicFile file(path);
  bool ok = false;
  try {
    ok = cv::imwrite(file.tempPath(), img);
  } catch (const cv::Exception& e) {
    throw Error(path, std::string("cannot write the CMC plot: ") + e.err);
  }
  if (!ok) throw Error(path, "cannot write the CMC plot (is the extension .png?)");
  file.commit();
}

}  // namespace rgbd_people::eval
