// HOTA with TrackEval's definitions (eval/hota.h; Luiten et al., IJCV 2021).
#include "rgbd_people/eval/hota.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "rgbd_people/core/assignment.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::eval {

const std::array<double, kHotaAlphas>& hotaAlphas() {
  static const std::array<double, kHotaAlphas> a = [] {
    std::array<double, kHotaAlphas> v{};
    for (std::size_t i = 0; i < kHotaAlphas; ++i) v[i] = 0.05 * double(i + 1);
    return v;
  }();
  return a;
}

namespace {

void require(bool ok, const std::string& problem) {
  if (!ok) throw Error("hota", problem);
}

double mean(const HotaMetrics::PerAlpha& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / double(v.size());
}

// The fields that follow from TP / FN / FP and AssA, AssRe, AssPr, LocA (TrackEval's _compute_final_fields).
void finalFields(HotaMetrics& m) {
  for (std::size_t a = 0; a < kHotaAlphas; ++a) {
    m.detre[a] = m.tp[a] / std::max(1.0, m.tp[a] + m.fn[a]);
    m.detpr[a] = m.tp[a] / std::max(1.0, m.tp[a] + m.fp[a]);
    m.deta[a] = m.tp[a] / std::max(1.0, m.tp[a] + m.fn[a] + m.fp[a]);
    m.hota[a] = std::sqrt(m.deta[a] * m.assa[a]);
  }
  m.HOTA = mean(m.hota);
  m.DetA = mean(m.deta);
  m.AssA = mean(m.assa);
  m.DetRe = mean(m.detre);
  m.DetPr = mean(m.detpr);
  m.AssRe = mean(m.assre);
  m.AssPr = mean(m.asspr);
  m.LocA = mean(m.loca);
  m.HOTA0 = m.hota[0];
  m.LocA0 = m.loca[0];
  m.HOTALocA0 = m.HOTA0 * m.LocA0;
}

}  // namespace

HotaMetrics computeHota(const std::vector<HotaFrame>& frames) {
  HotaMetrics m;
  m.frames = frames.size();
  // Dense indices of the ids, and the checks.
  std::map<int, Eigen::Index> gidx, tidx;
  std::size_t gt_dets = 0, tr_dets = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const HotaFrame& f = frames[k];
    const std::string where = "frame " + std::to_string(k);
    require(f.similarity.rows() == Eigen::Index(f.truth.size()) && f.similarity.cols() == Eigen::Index(f.hypotheses.size()),
            where + ": the similarity is " + std::to_string(f.similarity.rows()) + " x " + std::to_string(f.similarity.cols()) +
                " for " + std::to_string(f.truth.size()) + " truth x " + std::to_string(f.hypotheses.size()) + " hypotheses");
    require(std::set<int>(f.truth.begin(), f.truth.end()).size() == f.truth.size(), where + ": a truth id repeats");
    require(std::set<int>(f.hypotheses.begin(), f.hypotheses.end()).size() == f.hypotheses.size(),
            where + ": a hypothesis id repeats");
    for (Eigen::Index i = 0; i < f.similarity.size(); ++i) {
      const double s = f.similarity.data()[i];
      require(std::isfinite(s) && s >= 0 && s <= 1 + 1e-12, where + ": a similarity outside [0, 1]");
    }
    for (int g : f.truth) gidx.emplace(g, Eigen::Index(gidx.size()));
    for (int t : f.hypotheses) tidx.emplace(t, Eigen::Index(tidx.size()));
    gt_dets += f.truth.size();
    tr_dets += f.hypotheses.size();
  }
  if (tr_dets == 0 || gt_dets == 0) {  // TrackEval's early returns: nothing matched, LocA 1
    for (std::size_t a = 0; a < kHotaAlphas; ++a) {
      m.fn[a] = double(gt_dets);
      m.fp[a] = double(tr_dets);
      m.loca[a] = 1.0;
    }
    finalFields(m);
    return m;
  }
  const Eigen::Index ng = Eigen::Index(gidx.size()), nt = Eigen::Index(tidx.size());

  // 1. The global alignment of every (gt, hypothesis) trajectory pair: the per-frame similarities,
  // each normalised by the sums of its row and column (a soft per-frame IoU of the two ids), summed,
  // over the union of the frames of both.
  Eigen::MatrixXd potential = Eigen::MatrixXd::Zero(ng, nt);
  Eigen::VectorXd gt_count = Eigen::VectorXd::Zero(ng), tr_count = Eigen::VectorXd::Zero(nt);
  for (const HotaFrame& f : frames) {
    const Eigen::MatrixXd& s = f.similarity;
    const Eigen::VectorXd rows = s.rowwise().sum();
    const Eigen::RowVectorXd cols = s.colwise().sum();
    for (Eigen::Index i = 0; i < s.rows(); ++i)
      for (Eigen::Index j = 0; j < s.cols(); ++j) {
        const double denom = rows[i] + cols[j] - s(i, j);
        if (denom > 0) potential(gidx.at(f.truth[std::size_t(i)]), tidx.at(f.hypotheses[std::size_t(j)])) += s(i, j) / denom;
      }
    for (int g : f.truth) gt_count[gidx.at(g)] += 1;
    for (int t : f.hypotheses) tr_count[tidx.at(t)] += 1;
  }
  Eigen::MatrixXd global(ng, nt);
  for (Eigen::Index i = 0; i < ng; ++i)
    for (Eigen::Index j = 0; j < nt; ++j) global(i, j) = potential(i, j) / (gt_count[i] + tr_count[j] - potential(i, j));

  // 2. Per frame: the assignment maximising global alignment x similarity, then per alpha the pairs
  // with similarity >= alpha are the true positives.
  std::vector<Eigen::MatrixXd> matches(kHotaAlphas, Eigen::MatrixXd::Zero(ng, nt));
  const auto& alphas = hotaAlphas();
  for (const HotaFrame& f : frames) {
    const double ngt = double(f.truth.size()), ntr = double(f.hypotheses.size());
    if (f.truth.empty() || f.hypotheses.empty()) {
      for (std::size_t a = 0; a < kHotaAlphas; ++a) {
        m.fp[a] += ntr;
        m.fn[a] += ngt;
      }
      continue;
    }
    const Eigen::MatrixXd& s = f.similarity;
    Eigen::MatrixXd cost(s.rows(), s.cols());
    for (Eigen::Index i = 0; i < s.rows(); ++i)
      for (Eigen::Index j = 0; j < s.cols(); ++j)
        cost(i, j) = -global(gidx.at(f.truth[std::size_t(i)]), tidx.at(f.hypotheses[std::size_t(j)])) * s(i, j);
    // Every pair is allowed (scipy's linear_sum_assignment on the full matrix): a complete assignment
    // of min(rows, cols) pairs; the threshold on the similarity comes after.
    const std::vector<int> r2c = solveAssignment(cost);
    for (std::size_t a = 0; a < kHotaAlphas; ++a) {
      double tp = 0, loc = 0;
      for (std::size_t i = 0; i < r2c.size(); ++i) {
        if (r2c[i] < 0) continue;
        const double sim = s(Eigen::Index(i), r2c[i]);
        if (!(sim >= alphas[a])) continue;
        tp += 1;
        loc += sim;
        matches[a](gidx.at(f.truth[i]), tidx.at(f.hypotheses[std::size_t(r2c[i])])) += 1;
      }
      m.tp[a] += tp;
      m.fn[a] += ngt - tp;
      m.fp[a] += ntr - tp;
      m.loca[a] += loc;
    }
  }

  // 3. Association: per matched pair of trajectories TPA / (TPA + FNA + FPA) (recall, precision),
  // averaged over the true positives.
  for (std::size_t a = 0; a < kHotaAlphas; ++a) {
    const Eigen::MatrixXd& mc = matches[a];
    double assa = 0, assre = 0, asspr = 0;
    for (Eigen::Index i = 0; i < ng; ++i)
      for (Eigen::Index j = 0; j < nt; ++j) {
        const double c = mc(i, j);
        if (c == 0) continue;
        assa += c * c / std::max(1.0, gt_count[i] + tr_count[j] - c);
        assre += c * c / std::max(1.0, gt_count[i]);
        asspr += c * c / std::max(1.0, tr_count[j]);
      }
    m.assa[a] = assa / std::max(1.0, m.tp[a]);
    m.assre[a] = assre / std::max(1.0, m.tp[a]);
    m.asspr[a] = asspr / std::max(1.0, m.tp[a]);
    m.loca[a] = std::max(1e-10, m.loca[a]) / std::max(1e-10, m.tp[a]);
  }
  finalFields(m);
  return m;
}

HotaMetrics combineHota(const std::vector<HotaMetrics>& seqs) {
  HotaMetrics m;
  for (std::size_t a = 0; a < kHotaAlphas; ++a) {
    double assa = 0, assre = 0, asspr = 0, loca = 0;
    for (const HotaMetrics& s : seqs) {
      m.tp[a] += s.tp[a];
      m.fn[a] += s.fn[a];
      m.fp[a] += s.fp[a];
      assa += s.assa[a] * s.tp[a];
      assre += s.assre[a] * s.tp[a];
      asspr += s.asspr[a] * s.tp[a];
      loca += s.loca[a] * s.tp[a];
    }
    m.assa[a] = assa / std::max(1.0, m.tp[a]);
    m.assre[a] = assre / std::max(1.0, m.tp[a]);
    m.asspr[a] = asspr / std::max(1.0, m.tp[a]);
    m.loca[a] = std::max(1e-10, loca) / std::max(1e-10, m.tp[a]);
  }
  for (const HotaMetrics& s : seqs) m.frames += s.frames;
  finalFields(m);
  return m;
}

std::vector<HotaFrame> hotaFrames(const std::vector<MotFrame>& frames, const MotOptions& options,
                                  const std::string& source) {
  options.validate();
  std::vector<HotaFrame> out;
  out.reserve(frames.size());
  for (const MotFrame& f0 : frames) {
    const MotFrame f = withoutDontCare(f0, options, source);
    MotOptions check = options;  // the distances with every pair kept (only the values' checks matter here)
    check.min_iou = 1e-12;
    check.max_distance = 1e300;
    const Eigen::MatrixXd d = motDistances(f.truth, f.hypotheses, check, f.frame, source);
    HotaFrame h;
    for (const MotObject& t : f.truth) h.truth.push_back(t.id);
    for (const MotObject& x : f.hypotheses) h.hypotheses.push_back(x.id);
    h.similarity.resize(d.rows(), d.cols());
    for (Eigen::Index i = 0; i < d.rows(); ++i)
      for (Eigen::Index j = 0; j < d.cols(); ++j) {
        const double v = d(i, j);
        if (!std::isfinite(v)) {
          h.similarity(i, j) = 0.0;  // no overlap (or an empty union)
        } else if (options.mode == MotMode::Box2D) {
          h.similarity(i, j) = std::clamp(1.0 - v, 0.0, 1.0);  // the IoU
        } else {
          h.similarity(i, j) = std::max(0.0, 1.0 - v / options.max_distance);
        }
      }
    out.push_back(std::move(h));
  }
  return out;
}

}  // namespace rgbd_people::eval
