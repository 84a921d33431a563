// Long-term re-identification, part 3 (thesis 4.2.4-4.2.6): the skeleton descriptor, its nearest
// neighbour, one-vs-all and Generic SVM classifiers, and the combination with PCM (eq. 4.11).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/longterm.h"

namespace rgbd_people::reid {
namespace {

using Eigen::Vector3d;
using N = NiteJoint;

bool finiteVec(const Vector3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

/// Subjects in ascending order and, per sample, the index of its subject.
void indexLabels(const std::vector<int>& labels, std::vector<int>& subjects, std::vector<int>& index) {
  subjects = labels;
  std::sort(subjects.begin(), subjects.end());
  subjects.erase(std::unique(subjects.begin(), subjects.end()), subjects.end());
  index.resize(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    index[i] = static_cast<int>(std::lower_bound(subjects.begin(), subjects.end(), labels[i]) - subjects.begin());
  }
}

void checkData(const std::vector<SkeletonDescriptor>& x, const std::vector<int>& labels, const char* source) {
  if (x.empty()) throw Error(source, "no training descriptors");
  if (x.size() != labels.size()) {
    throw Error(source, std::to_string(x.size()) + " descriptors but " + std::to_string(labels.size()) + " labels");
  }
  for (const auto& d : x) {
    for (double v : d) {
      if (!std::isfinite(v)) throw Error(source, "a training descriptor is not finite");
    }
  }
}

void checkTest(const SkeletonDescriptor& d, const char* source) {
  for (double v : d) {
    if (!std::isfinite(v)) throw Error(source, "the test descriptor is not finite");
  }
}

/// splitmix64: a portable deterministic generator for the pair sampling.
struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
};

double rbf(const std::vector<double>& a, const std::vector<double>& b, double gamma) {
  double d2 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = a[i] - b[i];
    d2 += d * d;
  }
  return std::exp(-gamma * d2);
}

/// SMO with second-order working-set selection (Fan, Chen, Lin 2005, as LIBSVM) for
/// min 0.5 a'Qa - e'a, 0 <= a <= C, y'a = 0, Q_ij = y_i y_j K_ij. Returns alpha and sets rho.
std::vector<double> smo(const std::vector<float>& kernel, const std::vector<int>& y, double c, double& rho) {
  const std::size_t n = y.size();
  const double eps = 1e-3, tau = 1e-12;
  std::vector<double> a(n, 0.0), g(n, -1.0);
  auto kij = [&](std::size_t i, std::size_t j) { return static_cast<double>(kernel[i * n + j]); };
  const std::size_t max_iter = 100000 + 50 * n;
  for (std::size_t iter = 0; iter < max_iter; ++iter) {
    double gmax = -std::numeric_limits<double>::infinity(), gmax2 = -std::numeric_limits<double>::infinity();
    std::size_t i = n, j = n;
    for (std::size_t t = 0; t < n; ++t) {
      const bool up = (y[t] == +1 && a[t] < c) || (y[t] == -1 && a[t] > 0);
      if (up && -y[t] * g[t] >= gmax) {
        gmax = -y[t] * g[t];
        i = t;
      }
    }
    if (i == n) break;
    double obj_min = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < n; ++t) {
      const bool low = (y[t] == +1 && a[t] > 0) || (y[t] == -1 && a[t] < c);
      if (!low) continue;
      const double yg = y[t] * g[t];
      if (yg >= gmax2) gmax2 = yg;
      const double b = gmax + yg;
      if (b > 0) {
        double quad = kij(i, i) + kij(t, t) - 2.0 * kij(i, t);
        if (quad <= 0) quad = tau;
        const double obj = -(b * b) / quad;
        if (obj <= obj_min) {
          obj_min = obj;
          j = t;
        }
      }
    }
    if (gmax + gmax2 < eps || j == n) break;
    // Update alpha_i, alpha_j (LIBSVM's Solver::Solve).
    const double qii = kij(i, i), qjj = kij(j, j), qij = y[i] * y[j] * kij(i, j);
    const double old_ai = a[i], old_aj = a[j];
    if (y[i] != y[j]) {
      double quad = qii + qjj + 2 * qij;
      if (quad <= 0) quad = tau;
      const double delta = (-g[i] - g[j]) / quad;
      const double diff = a[i] - a[j];
      a[i] += delta;
      a[j] += delta;
      if (diff > 0) {
        if (a[j] < 0) { a[j] = 0; a[i] = diff; }
      } else {
        if (a[i] < 0) { a[i] = 0; a[j] = -diff; }
      }
      if (diff > 0) {
        if (a[i] > c) { a[i] = c; a[j] = c - diff; }
      } else {
        if (a[j] > c) { a[j] = c; a[i] = c + diff; }
      }
    } else {
      double quad = qii + qjj - 2 * qij;
      if (quad <= 0) quad = tau;
      const double delta = (g[i] - g[j]) / quad;
      const double sum = a[i] + a[j];
      a[i] -= delta;
      a[j] += delta;
      if (sum > c) {
        if (a[i] > c) { a[i] = c; a[j] = sum - c; }
      } else {
        if (a[j] < 0) { a[j] = 0; a[i] = sum; }
      }
      if (sum > c) {
        if (a[j] > c) { a[j] = c; a[i] = sum - c; }
      } else {
        if (a[i] < 0) { a[i] = 0; a[j] = sum; }
      }
    }
    const double dai = a[i] - old_ai, daj = a[j] - old_aj;
    for (std::size_t t = 0; t < n; ++t) {
      g[t] += y[t] * (y[i] * kij(t, i) * dai + y[j] * kij(t, j) * daj);
    }
  }
  // rho: mean of y_i g_i over free alphas, else the middle of the feasible interval.
  double ub = std::numeric_limits<double>::infinity(), lb = -std::numeric_limits<double>::infinity(), sum = 0;
  std::size_t free = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const double yg = y[t] * g[t];
    if (a[t] >= c) {
      if (y[t] == -1) ub = std::min(ub, yg); else lb = std::max(lb, yg);
    } else if (a[t] <= 0) {
      if (y[t] == +1) ub = std::min(ub, yg); else lb = std::max(lb, yg);
    } else {
      ++free;
      sum += yg;
    }
  }
  rho = free > 0 ? sum / static_cast<double>(free) : 0.5 * (ub + lb);
  return a;
}

std::vector<float> kernelMatrix(const std::vector<std::vector<double>>& rows, double gamma) {
  const std::size_t n = rows.size();
  std::vector<float> k(n * n);
  for (std::size_t i = 0; i < n; ++i) {
    k[i * n + i] = 1.0f;
    for (std::size_t j = i + 1; j < n; ++j) k[i * n + j] = k[j * n + i] = static_cast<float>(rbf(rows[i], rows[j], gamma));
  }
  return k;
}

double gammaOf(const LongTermReidOptions& o) {
  return o.svm_gamma > 0 ? o.svm_gamma : 1.0 / static_cast<double>(kSkeletonFeatureCount);
}

}  // namespace

// ---- descriptor -----------------------------------------------------------------------------------

SkeletonDescriptor skeletonDescriptor(const Skeleton& skeleton, const Vector3d& up, double offset) {
  const char* source = "reid::skeletonDescriptor";
  if (!finiteVec(up) || !std::isfinite(offset) || std::abs(up.norm() - 1.0) > 1e-6) {
    throw Error(source, "the ground plane needs a finite unit normal and a finite offset");
  }
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    if (!finiteVec(skeleton[i].position)) {
      throw Error(source, "joint " + Skeleton::jointName(skeleton.jointSet(), i) + " is not finite");
    }
  }
  const Skeleton s = skeleton.jointSet() == JointSet::Nite15 ? skeleton : skeleton.toJointSet(JointSet::Nite15);
  auto p = [&](N j) -> const Vector3d& { return s[j].position; };
  auto dist = [&](N a, N b) { return (p(a) - p(b)).norm(); };
  const Vector3d mid_hip = 0.5 * (p(N::LeftHip) + p(N::RightHip));
  SkeletonDescriptor d{};
  d[0] = up.dot(p(N::Head)) + offset;                                    // a head height
  d[1] = up.dot(p(N::Neck)) + offset;                                    // b neck height
  d[2] = dist(N::Neck, N::LeftShoulder);                                 // c
  d[3] = dist(N::Neck, N::RightShoulder);                                // d
  d[4] = dist(N::Torso, N::RightShoulder);                               // e
  d[5] = dist(N::RightShoulder, N::RightElbow) + dist(N::RightElbow, N::RightHand);  // f right arm
  d[6] = dist(N::LeftShoulder, N::LeftElbow) + dist(N::LeftElbow, N::LeftHand);      // g left arm
  d[7] = dist(N::RightHip, N::RightKnee);                                // h right upper leg
  d[8] = dist(N::LeftHip, N::LeftKnee);                                  // i left upper leg
  d[9] = (p(N::Neck) - mid_hip).norm();                                  // j torso length
  d[10] = dist(N::RightHip, N::LeftHip);                                 // k
  if (!(d[7] > 0) || !(d[8] > 0)) throw Error(source, "an upper leg has zero length");
  d[11] = d[9] / d[7];                                                   // l = j / h
  d[12] = d[9] / d[8];                                                   // m = j / i
  return d;
}

SkeletonDescriptor skeletonDescriptor(const Skeleton& skeleton, const GroundPlane& ground) {
  if (!ground.valid()) throw Error("reid::skeletonDescriptor", "the ground plane is not valid");
  return skeletonDescriptor(skeleton, ground.normal(), ground.offset());
}

// ---- nearest neighbour ----------------------------------------------------------------------------

SkeletonNearestNeighbour::SkeletonNearestNeighbour(std::vector<SkeletonDescriptor> descriptors, std::vector<int> labels)
    : x_(std::move(descriptors)) {
  checkData(x_, labels, "reid::SkeletonNearestNeighbour");
  indexLabels(labels, subjects_, label_index_);
}

std::vector<double> SkeletonNearestNeighbour::distances(const SkeletonDescriptor& test) const {
  checkTest(test, "reid::SkeletonNearestNeighbour");
  std::vector<double> best(subjects_.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < x_.size(); ++i) {
    double d2 = 0;
    for (std::size_t f = 0; f < kSkeletonFeatureCount; ++f) {
      const double d = test[f] - x_[i][f];
      d2 += d * d;
    }
    double& b = best[static_cast<std::size_t>(label_index_[i])];
    b = std::min(b, d2);
  }
  for (double& b : best) b = std::sqrt(b);
  return best;
}

// ---- SVM ------------------------------------------------------------------------------------------

void RbfSvm::train(const std::vector<std::vector<double>>& rows, const std::vector<int>& y, double c, double gamma) {
  const char* source = "reid::RbfSvm";
  if (rows.empty() || rows.size() != y.size()) throw Error(source, "empty or mismatched training data");
  if (!(c > 0) || !(gamma > 0) || !std::isfinite(c) || !std::isfinite(gamma)) throw Error(source, "C and gamma must be > 0");
  bool pos = false, neg = false;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (y[i] != 1 && y[i] != -1) throw Error(source, "labels must be +1 or -1");
    (y[i] > 0 ? pos : neg) = true;
    if (rows[i].size() != rows[0].size()) throw Error(source, "rows of different lengths");
    for (double v : rows[i]) {
      if (!std::isfinite(v)) throw Error(source, "a training value is not finite");
    }
  }
  if (!pos || !neg) throw Error(source, "both classes are needed");
  gamma_ = gamma;
  const std::vector<float> k = kernelMatrix(rows, gamma);
  double rho = 0;
  const std::vector<double> a = smo(k, y, c, rho);
  sv_.clear();
  coef_.clear();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > 0) {
      sv_.push_back(rows[i]);
      coef_.push_back(a[i] * y[i]);
    }
  }
  b_ = -rho;
}

double RbfSvm::decision(const std::vector<double>& x) const {
  double s = b_;
  for (std::size_t i = 0; i < sv_.size(); ++i) s += coef_[i] * rbf(sv_[i], x, gamma_);
  return s;
}

// ---- one-vs-all -----------------------------------------------------------------------------------

namespace {
// Mean and 1 / standard deviation (1 where it is ~0) of each of the first `dims` features of rows x.
template <class Rows, class Out>
void statistics(const Rows& x, std::size_t dims, Out& mean, Out& scale) {
  for (std::size_t f = 0; f < dims; ++f) {
    double m = 0, v = 0;
    for (const auto& d : x) m += d[f];
    m /= static_cast<double>(x.size());
    for (const auto& d : x) v += (d[f] - m) * (d[f] - m);
    const double sd = std::sqrt(v / static_cast<double>(x.size()));
    mean[f] = m;
    scale[f] = sd > 1e-9 ? 1.0 / sd : 1.0;
  }
}
}  // namespace

OneVsAllSvm::OneVsAllSvm(const std::vector<std::vector<double>>& data, const std::vector<int>& labels,
                         const LongTermReidOptions& options) {
  const char* source = "reid::OneVsAllSvm";
  options.validate();
  if (data.empty()) throw Error(source, "no training rows");
  if (data.size() != labels.size())
    throw Error(source, std::to_string(data.size()) + " rows but " + std::to_string(labels.size()) + " labels");
  const std::size_t dims = data.front().size();
  if (dims == 0) throw Error(source, "empty rows");
  for (const auto& r : data) {
    if (r.size() != dims) throw Error(source, "rows of different lengths");
    for (double v : r)
      if (!std::isfinite(v)) throw Error(source, "a training row is not finite");
  }
  std::vector<int> index;
  indexLabels(labels, subjects_, index);
  if (subjects_.size() < 2) throw Error(source, "one-vs-all needs at least two subjects");
  mean_.assign(dims, 0.0);
  scale_.assign(dims, 1.0);
  statistics(data, dims, mean_, scale_);
  std::vector<std::vector<double>> rows;
  rows.reserve(data.size());
  for (const auto& d : data) {
    std::vector<double> r(dims);
    for (std::size_t f = 0; f < dims; ++f) r[f] = (d[f] - mean_[f]) * scale_[f];
    rows.push_back(std::move(r));
  }
  const double gamma = options.svm_gamma > 0 ? options.svm_gamma : 1.0 / static_cast<double>(dims);
  const std::vector<float> k = kernelMatrix(rows, gamma);
  for (std::size_t s = 0; s < subjects_.size(); ++s) {
    std::vector<int> y(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) y[i] = index[i] == static_cast<int>(s) ? 1 : -1;
    double rho = 0;
    const std::vector<double> a = smo(k, y, options.svm_c, rho);
    RbfSvm svm;
    svm.gamma_ = gamma;
    svm.b_ = -rho;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i] > 0) {
        svm.sv_.push_back(rows[i]);
        svm.coef_.push_back(a[i] * y[i]);
      }
    }
    svms_.push_back(std::move(svm));
  }
}

std::vector<double> OneVsAllSvm::distances(const std::vector<double>& test) const {
  if (test.size() != mean_.size())
    throw Error("reid::OneVsAllSvm", "a test row of " + std::to_string(test.size()) + " values, not " + std::to_string(mean_.size()));
  std::vector<double> x(test.size());
  for (std::size_t f = 0; f < x.size(); ++f) {
    if (!std::isfinite(test[f])) throw Error("reid::OneVsAllSvm", "the test row is not finite");
    x[f] = (test[f] - mean_[f]) * scale_[f];
  }
  std::vector<double> out;
  out.reserve(svms_.size());
  for (const auto& s : svms_) out.push_back(-s.decision(x));
  return out;
}

SkeletonOneVsAllSvm::SkeletonOneVsAllSvm(const std::vector<SkeletonDescriptor>& descriptors, const std::vector<int>& labels,
                                         const LongTermReidOptions& options) {
  const char* source = "reid::SkeletonOneVsAllSvm";
  checkData(descriptors, labels, source);
  std::vector<std::vector<double>> rows;
  rows.reserve(descriptors.size());
  for (const auto& d : descriptors) rows.emplace_back(d.begin(), d.end());
  svm_ = std::make_unique<OneVsAllSvm>(rows, labels, options);
  subjects_ = svm_->subjects();
}

std::vector<double> SkeletonOneVsAllSvm::distances(const SkeletonDescriptor& test) const {
  checkTest(test, "reid::SkeletonOneVsAllSvm");
  return svm_->distances(std::vector<double>(test.begin(), test.end()));
}

// ---- generic SVM ----------------------------------------------------------------------------------

SkeletonGenericSvm::SkeletonGenericSvm(const std::vector<SkeletonDescriptor>& descriptors, const std::vector<int>& labels,
                                       const LongTermReidOptions& options) {
  const char* source = "reid::SkeletonGenericSvm";
  options.validate();
  checkData(descriptors, labels, source);
  SkeletonDescriptor mean{};
  statistics(descriptors, kSkeletonFeatureCount, mean, scale_);
  std::vector<int> subjects, index;
  indexLabels(labels, subjects, index);
  if (subjects.size() < 2) throw Error(source, "the generic SVM needs at least two subjects");
  std::vector<std::pair<std::size_t, std::size_t>> pos, neg;
  for (std::size_t i = 0; i < descriptors.size(); ++i) {
    for (std::size_t j = i + 1; j < descriptors.size(); ++j) (index[i] == index[j] ? pos : neg).emplace_back(i, j);
  }
  if (pos.empty()) throw Error(source, "no subject has two descriptors: no positive pair");
  const std::size_t want = static_cast<std::size_t>(options.generic_max_pairs);
  SplitMix rng{0x5eed};
  auto sample = [&](std::vector<std::pair<std::size_t, std::size_t>>& v, std::size_t m) {
    if (v.size() <= m) return;
    for (std::size_t t = 0; t < m; ++t) std::swap(v[t], v[t + rng.below(v.size() - t)]);  // partial Fisher-Yates
    v.resize(m);
  };
  sample(pos, want);
  sample(neg, std::max<std::size_t>(pos.size(), 1));
  std::vector<std::vector<double>> rows;
  std::vector<int> y;
  auto pairRow = [&](std::size_t i, std::size_t j) {
    std::vector<double> r(kSkeletonFeatureCount);
    for (std::size_t f = 0; f < kSkeletonFeatureCount; ++f) r[f] = std::abs(descriptors[i][f] - descriptors[j][f]) * scale_[f];
    return r;
  };
  for (const auto& [i, j] : pos) {
    rows.push_back(pairRow(i, j));
    y.push_back(+1);
  }
  for (const auto& [i, j] : neg) {
    rows.push_back(pairRow(i, j));
    y.push_back(-1);
  }
  svm_.train(rows, y, options.svm_c, gammaOf(options));
  add(descriptors, labels);
}

void SkeletonGenericSvm::add(const std::vector<SkeletonDescriptor>& descriptors, const std::vector<int>& labels) {
  checkData(descriptors, labels, "reid::SkeletonGenericSvm");
  std::vector<int> all;
  all.reserve(label_index_.size() + labels.size());
  for (int li : label_index_) all.push_back(subjects_[static_cast<std::size_t>(li)]);
  all.insert(all.end(), labels.begin(), labels.end());
  x_.insert(x_.end(), descriptors.begin(), descriptors.end());
  indexLabels(all, subjects_, label_index_);
}

double SkeletonGenericSvm::sameness(const SkeletonDescriptor& a, const SkeletonDescriptor& b) const {
  std::vector<double> r(kSkeletonFeatureCount);
  for (std::size_t f = 0; f < kSkeletonFeatureCount; ++f) r[f] = std::abs(a[f] - b[f]) * scale_[f];
  return svm_.decision(r);
}

std::vector<double> SkeletonGenericSvm::distances(const SkeletonDescriptor& test) const {
  checkTest(test, "reid::SkeletonGenericSvm");
  std::vector<double> best(subjects_.size(), -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < x_.size(); ++i) {
    double& b = best[static_cast<std::size_t>(label_index_[i])];
    b = std::max(b, sameness(test, x_[i]));
  }
  for (double& b : best) b = -b;
  return best;
}

// ---- combination ----------------------------------------------------------------------------------

std::vector<double> combineDistances(const std::vector<double>& fitness, const std::vector<double>& skeleton) {
  if (fitness.size() != skeleton.size()) {
    throw Error("reid::combineDistances", std::to_string(fitness.size()) + " fitness scores but " +
                                              std::to_string(skeleton.size()) + " skeleton distances");
  }
  std::vector<double> d(fitness.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = fitness[i] * skeleton[i];  // eq. 4.11
  return d;
}

int argmin(const std::vector<double>& values) {
  if (values.empty()) return -1;
  return static_cast<int>(std::min_element(values.begin(), values.end()) - values.begin());
}

}  // namespace rgbd_people::reid
