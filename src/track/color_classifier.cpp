// The online colour appearance classifier (thesis 3.5): 3D colour histograms with a summed-volume
// table, random parallelepiped weak classifiers and online Adaboost with selectors
// (Grabner & Bischof 2006). docs/tracking-appearance.md.
#include "rgbd_people/track/color_classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__GNUC__) && defined(__x86_64__)
#define RGBDP_COLOR_AVX2 1  // an AVX2 selector loop, chosen at run time
#include <immintrin.h>
#endif

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd_people/core/error.h"

namespace rgbd_people {

void ColorClassifierOptions::validate() const {
  auto need = [](bool ok, const char* key, const std::string& what) {
    if (!ok) throw Error("color_classifier", std::string(key) + ": " + what);
  };
  need(enumName(color_space)[0] != '?', "color_space", "must be hsv, rgb, lab or luv");
  need(bins >= 2 && bins <= 64, "bins", "must lie in [2, 64], got " + std::to_string(bins));
  need(weak_classifiers >= 1 && weak_classifiers <= 100000, "weak_classifiers",
       "must lie in [1, 100000], got " + std::to_string(weak_classifiers));
  need(selectors >= 1 && selectors <= weak_classifiers, "selectors",
       "must lie in [1, weak_classifiers], got " + std::to_string(selectors));
  need(max_samples >= 0, "max_samples", "must not be negative (0 = all samples), got " + std::to_string(max_samples));
  need(replace_per_update >= 0 && replace_per_update <= weak_classifiers - selectors, "replace_per_update",
       "must lie in [0, weak_classifiers - selectors], got " + std::to_string(replace_per_update));
}

namespace track {

const char* toString(ColorSpace space) { return enumName(space); }

ColorSpace colorSpaceFromString(const std::string& name) {
  ColorSpace space = ColorSpace::HSV;
  if (enumFromName(name, space)) return space;
  throw Error("color_classifier", "unknown colour space '" + printableExcerpt(name) + "' (expected rgb, hsv, lab or luv)");
}

// ---- histogram ---------------------------------------------------------------------------------

ColorHistogram ColorHistogram::fromBgr(const std::vector<cv::Vec3b>& bgr, ColorSpace space, int bins,
                                       int max_samples) {
  if (bins < 2 || bins > 64)
    throw Error("color_classifier", "histogram bins must lie in [2, 64], got " + std::to_string(bins));
  ColorHistogram h;
  h.bins_ = bins;
  const std::size_t n_all = bgr.size();
  if (n_all == 0) return h;

  // Evenly strided subset when there are more samples than max_samples.
  std::vector<cv::Vec3b> subset;
  const cv::Vec3b* data = bgr.data();
  std::size_t n = n_all;
  if (max_samples > 0 && n_all > static_cast<std::size_t>(max_samples)) {
    n = static_cast<std::size_t>(max_samples);
    subset.resize(n);
    for (std::size_t i = 0; i < n; ++i) subset[i] = bgr[i * n_all / n];
    data = subset.data();
  }
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error("color_classifier", "too many colour samples (" + std::to_string(n) + ")");

  const cv::Mat in(1, static_cast<int>(n), CV_8UC3, const_cast<cv::Vec3b*>(data));
  cv::Mat converted;
  int c0 = 0, c1 = 1, c2 = 2;  // channel order of the histogram axes in the converted pixels
  int scale0 = 256;            // range of channel 0 (HSV hue: 180)
  switch (space) {
    case ColorSpace::RGB: converted = in; c0 = 2; c2 = 0; break;  // axes R, G, B
    case ColorSpace::HSV: cv::cvtColor(in, converted, cv::COLOR_BGR2HSV); scale0 = 180; break;
    case ColorSpace::Lab: cv::cvtColor(in, converted, cv::COLOR_BGR2Lab); break;
    case ColorSpace::Luv: cv::cvtColor(in, converted, cv::COLOR_BGR2Luv); break;
  }

  const int b = bins, s = bins + 1;
  h.cells_.assign(static_cast<std::size_t>(b) * b * b, 0.0f);
  h.table_.assign(static_cast<std::size_t>(s) * s * s, 0.0f);
  const auto* px = converted.ptr<cv::Vec3b>(0);
  // Bin lookup tables (hue values above 179 cannot occur, clamp anyway).
  std::array<std::uint8_t, 256> lut0{}, lut{};
  for (int v = 0; v < 256; ++v) {
    lut0[v] = static_cast<std::uint8_t>(std::min(b - 1, v * b / scale0));
    lut[v] = static_cast<std::uint8_t>(v * b / 256);
  }
  // Counts go straight into the table at (i+1, j+1, k+1); the prefix sums of integers are exact in float.
  for (std::size_t p = 0; p < n; ++p) {
    const int i = lut0[px[p][c0]], j = lut[px[p][c1]], k = lut[px[p][c2]];
    h.table_[(static_cast<std::size_t>(i + 1) * s + (j + 1)) * s + (k + 1)] += 1.0f;
  }
  const float inv = 1.0f / static_cast<float>(n);
  for (int i = 0; i < b; ++i)
    for (int j = 0; j < b; ++j)
      for (int k = 0; k < b; ++k)
        h.cells_[(static_cast<std::size_t>(i) * b + j) * b + k] =
            h.table_[(static_cast<std::size_t>(i + 1) * s + (j + 1)) * s + (k + 1)] * inv;
  float* t = h.table_.data();
  const std::size_t row = s, plane = static_cast<std::size_t>(s) * s;
  for (std::size_t i = 1; i < static_cast<std::size_t>(s); ++i)  // along k
    for (std::size_t j = 1; j < static_cast<std::size_t>(s); ++j) {
      float* r = t + i * plane + j * row;
      for (std::size_t k = 1; k < static_cast<std::size_t>(s); ++k) r[k] += r[k - 1];
    }
  for (std::size_t i = 1; i < static_cast<std::size_t>(s); ++i)  // along j
    for (std::size_t j = 2; j < static_cast<std::size_t>(s); ++j) {
      float* r = t + i * plane + j * row;
      const float* q = r - row;
      for (std::size_t k = 1; k < static_cast<std::size_t>(s); ++k) r[k] += q[k];
    }
  for (std::size_t i = 2; i < static_cast<std::size_t>(s); ++i) {  // along i
    float* r = t + i * plane;
    const float* q = r - plane;
    for (std::size_t k = row; k < plane; ++k) r[k] += q[k];
  }
  for (float& v : h.table_) v *= inv;
  h.samples_ = n;
  return h;
}

double ColorHistogram::at(int i, int j, int k) const {
  if (empty() || i < 0 || j < 0 || k < 0 || i >= bins_ || j >= bins_ || k >= bins_) return 0.0;
  return cells_[(static_cast<std::size_t>(i) * bins_ + j) * bins_ + k];
}

double ColorHistogram::boxSum(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const {
  if (empty()) return 0.0;
  std::array<std::size_t, 3> a{}, z{};  // table coordinates: a = lo, z = hi + 1
  for (int c = 0; c < 3; ++c) {
    const int l = std::max(lo[c], 0), h = std::min(hi[c], bins_ - 1);
    if (l > h) return 0.0;
    a[c] = static_cast<std::size_t>(l);
    z[c] = static_cast<std::size_t>(h) + 1;
  }
  const std::size_t s = static_cast<std::size_t>(bins_) + 1;
  auto T = [&](std::size_t i, std::size_t j, std::size_t k) { return static_cast<double>(table_[(i * s + j) * s + k]); };
  return T(z[0], z[1], z[2]) - T(a[0], z[1], z[2]) - T(z[0], a[1], z[2]) - T(z[0], z[1], a[2]) + T(a[0], a[1], z[2]) +
         T(a[0], z[1], a[2]) + T(z[0], a[1], a[2]) - T(a[0], a[1], a[2]);
}

double bhattacharyyaDistance(const ColorHistogram& a, const ColorHistogram& b) {
  if (a.empty() || b.empty()) return 1.0;
  if (a.bins() != b.bins())
    throw Error("color_classifier", "Bhattacharyya distance of histograms with " + std::to_string(a.bins()) + " and " +
                                        std::to_string(b.bins()) + " bins");
  double bc = 0.0;
  const int n = a.bins();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double p = a.at(i, j, k), q = b.at(i, j, k);
        if (p > 0 && q > 0) bc += std::sqrt(p * q);
      }
  return std::sqrt(std::max(0.0, 1.0 - bc));
}

// ---- online Adaboost ---------------------------------------------------------------------------

namespace {

/// Memory of the online statistics, in updates (frames): the class means of the weak classifiers
/// and the selectors' error accumulators forget with this time constant (project choice, so that
/// the classifier follows slow appearance changes and new weak classifiers can win a selector).
constexpr double kMemory = 50.0;
/// Importance of one sample is kept within [1e-3, 1e2] times its initial importance.
constexpr double kLambdaMin = 1e-3, kLambdaMax = 1e2;
/// Class means closer than this give a weak classifier without information (output 0).
constexpr float kTieEpsilon = 1e-5f;

#if defined(RGBDP_COLOR_AVX2)
/// The AVX2 version of accumulateArgmin (same operations, 8 lanes, two accumulators; chosen at run
/// time). n is a multiple of 16.
__attribute__((target("avx2"))) int accumulateArgminAvx2(float* wr, const float* miss, const float* pen, int n,
                                                           float lam) {
  const __m256 vlam = _mm256_set1_ps(lam);
  __m256 b0 = _mm256_set1_ps(std::numeric_limits<float>::infinity()), b1 = b0;
  __m256i i0 = _mm256_setzero_si256(), i1 = i0;
  __m256i x0 = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), x1 = _mm256_add_epi32(x0, _mm256_set1_epi32(8));
  const __m256i step = _mm256_set1_epi32(16);
  for (int m = 0; m < n; m += 16) {
    const __m256 v0 = _mm256_add_ps(_mm256_loadu_ps(wr + m), _mm256_mul_ps(vlam, _mm256_loadu_ps(miss + m)));
    const __m256 v1 = _mm256_add_ps(_mm256_loadu_ps(wr + m + 8), _mm256_mul_ps(vlam, _mm256_loadu_ps(miss + m + 8)));
    _mm256_storeu_ps(wr + m, v0);
    _mm256_storeu_ps(wr + m + 8, v1);
    const __m256 k0 = _mm256_add_ps(v0, _mm256_loadu_ps(pen + m));
    const __m256 k1 = _mm256_add_ps(v1, _mm256_loadu_ps(pen + m + 8));
    const __m256 lt0 = _mm256_cmp_ps(k0, b0, _CMP_LT_OQ), lt1 = _mm256_cmp_ps(k1, b1, _CMP_LT_OQ);
    b0 = _mm256_min_ps(k0, b0);
    b1 = _mm256_min_ps(k1, b1);
    i0 = _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(i0), _mm256_castsi256_ps(x0), lt0));
    i1 = _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(i1), _mm256_castsi256_ps(x1), lt1));
    x0 = _mm256_add_epi32(x0, step);
    x1 = _mm256_add_epi32(x1, step);
  }
  // Least value over all lanes, then the least index among the lanes holding it.
  __m256 mn = _mm256_min_ps(b0, b1);
  mn = _mm256_min_ps(mn, _mm256_permute2f128_ps(mn, mn, 1));
  mn = _mm256_min_ps(mn, _mm256_shuffle_ps(mn, mn, _MM_SHUFFLE(1, 0, 3, 2)));
  mn = _mm256_min_ps(mn, _mm256_shuffle_ps(mn, mn, _MM_SHUFFLE(2, 3, 0, 1)));
  const __m256i big = _mm256_set1_epi32(std::numeric_limits<std::int32_t>::max());
  const __m256i c0 = _mm256_blendv_epi8(big, i0, _mm256_castps_si256(_mm256_cmp_ps(b0, mn, _CMP_EQ_OQ)));
  const __m256i c1 = _mm256_blendv_epi8(big, i1, _mm256_castps_si256(_mm256_cmp_ps(b1, mn, _CMP_EQ_OQ)));
  __m256i c = _mm256_min_epi32(c0, c1);
  c = _mm256_min_epi32(c, _mm256_permute2x128_si256(c, c, 1));
  c = _mm256_min_epi32(c, _mm256_shuffle_epi32(c, _MM_SHUFFLE(1, 0, 3, 2)));
  c = _mm256_min_epi32(c, _mm256_shuffle_epi32(c, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm256_cvtsi256_si32(c);
}
const bool kHaveAvx2 = [] {
  __builtin_cpu_init();  // may run before libgcc's own CPU detection (static initialization order)
  return __builtin_cpu_supports("avx2") != 0;
}();
#endif

/// Adds lam * miss[m] to wr[m] for m < n (n a multiple of kLanes) and returns the first m of least
/// wr[m] + pen[m]. The selector's inner loop: SSE2, four independent (min, index) accumulators of
/// 4 lanes each so that the minimum's latency does not serialize the loop.
constexpr int kLanes = 16;  // padding: a multiple of the loops' 16 weak classifiers
int accumulateArgmin(float* wr, const float* miss, const float* pen, int n, float lam) {
#if defined(RGBDP_COLOR_AVX2)
  if (kHaveAvx2) return accumulateArgminAvx2(wr, miss, pen, n, lam);
#endif
#if defined(__SSE2__)
  const __m128 vlam = _mm_set1_ps(lam);
  __m128 best[4];
  __m128i best_i[4], idx[4];
  for (int k = 0; k < 4; ++k) {
    best[k] = _mm_set1_ps(std::numeric_limits<float>::infinity());
    best_i[k] = _mm_setzero_si128();
    idx[k] = _mm_setr_epi32(4 * k, 4 * k + 1, 4 * k + 2, 4 * k + 3);
  }
  const __m128i step = _mm_set1_epi32(16);
  for (int m = 0; m < n; m += 16) {
    for (int k = 0; k < 4; ++k) {
      const int o = m + 4 * k;
      const __m128 v = _mm_add_ps(_mm_loadu_ps(wr + o), _mm_mul_ps(vlam, _mm_loadu_ps(miss + o)));
      _mm_storeu_ps(wr + o, v);
      const __m128 key = _mm_add_ps(v, _mm_loadu_ps(pen + o));
      const __m128i lt = _mm_castps_si128(_mm_cmplt_ps(key, best[k]));
      best[k] = _mm_min_ps(key, best[k]);
      best_i[k] = _mm_or_si128(_mm_and_si128(lt, idx[k]), _mm_andnot_si128(lt, best_i[k]));
      idx[k] = _mm_add_epi32(idx[k], step);
    }
  }
  alignas(16) float bv[16];
  alignas(16) std::int32_t bi[16];
  for (int k = 0; k < 4; ++k) {
    _mm_store_ps(bv + 4 * k, best[k]);
    _mm_store_si128(reinterpret_cast<__m128i*>(bi + 4 * k), best_i[k]);
  }
  // Lexicographic (value, index) minimum = the first index of the least value.
  int r = bi[0];
  float rv = bv[0];
  for (int l = 1; l < 16; ++l)
    if (bv[l] < rv || (bv[l] == rv && bi[l] < r)) {
      rv = bv[l];
      r = bi[l];
    }
  return r;
#else
  float best = std::numeric_limits<float>::infinity();
  int r = 0;
  for (int m = 0; m < n; ++m) {
    const float v = wr[m] + lam * miss[m];
    wr[m] = v;
    const float key = v + pen[m];
    if (key < best) {
      best = key;
      r = m;
    }
  }
  return r;
#endif
}

}  // namespace

struct OnlineColorClassifier::Impl {
  ColorClassifierOptions opt;
  std::mt19937_64 rng;
  int bins = 16, M = 0, S = 0;
  int Mp = 0;  // M rounded up to a multiple of kLanes (row stride of the selector arrays)

  // Weak classifier pool (structure of arrays).
  std::vector<std::array<int, 3>> lo, hi;
  std::vector<float> mean_pos, mean_neg;    // running class means of the feature value
  std::vector<float> weight_pos, weight_neg;  // accumulated weight behind each mean (capped at kMemory)
  std::vector<float> threshold, parity;       // decision rule h = parity * sign(f - threshold)
  /// The box's 8 corners in the summed-volume table, in the order of the inclusion-exclusion signs
  /// + - - - + + + -.
  std::vector<std::array<std::int32_t, 8>> corner;

  // Selectors: wrong[n * Mp + m] accumulates the importance of the samples weak classifier m got
  // wrong in selector n; total[n] the importance of all samples seen by selector n (the same for
  // every weak classifier of a selector, so error = wrong / total).
  std::vector<float> wrong;
  std::vector<float> total;
  std::vector<int> selected;   // weak classifier of each selector (-1: none yet)
  std::vector<double> alpha;   // its weight
  std::vector<double> error;   // its error after the last sample
  /// Forgetting without touching every accumulator each update: new importance is added multiplied
  /// by `gain`, which grows by 1 / (1 - 1 / kMemory) per update (errors are ratios, so the common
  /// scale cancels); everything is rescaled when gain gets large.
  double gain = 1.0;

  // Scratch per update.
  std::vector<float> feat;    // [sample][m]
  std::vector<float> miss;    // [sample][Mp]: 0 correct, 1 wrong, 0.5 no information
  std::vector<float> penalty; // [sample][Mp]: +inf for weak classifiers taken by an earlier selector
  std::vector<double> lambda, lambda0;  // [sample]: importance, initial importance

  Impl(const ColorClassifierOptions& o, std::uint64_t seed) : opt(o), rng(seed) {
    opt.validate();
    bins = opt.bins;
    M = opt.weak_classifiers;
    S = opt.selectors;
    Mp = (M + kLanes - 1) / kLanes * kLanes;
    lo.resize(M);
    hi.resize(M);
    corner.resize(M);
    mean_pos.assign(M, 0.0f);
    mean_neg.assign(M, 0.0f);
    weight_pos.assign(M, 0.0f);
    weight_neg.assign(M, 0.0f);
    threshold.assign(M, 0.0f);
    parity.assign(M, 0.0f);
    for (int m = 0; m < M; ++m) drawBox(m);
    wrong.assign(static_cast<std::size_t>(S) * Mp, 1.0f);  // prior: one correct and one wrong unit
    total.assign(S, 2.0f);
    selected.assign(S, -1);
    alpha.assign(S, 0.0);
    error.assign(S, 0.5);

  }

  std::uint64_t uniform(std::uint64_t n) { return rng() % n; }  // n small: negligible bias, portable

  /// A random box: per channel a width 1..max(1, bins/2) and a start so that it fits.
  void drawBox(int m) {
    const int max_w = std::max(1, bins / 2);
    for (int c = 0; c < 3; ++c) {
      const int w = 1 + static_cast<int>(uniform(static_cast<std::uint64_t>(max_w)));
      const int l = static_cast<int>(uniform(static_cast<std::uint64_t>(bins - w + 1)));
      lo[m][c] = l;
      hi[m][c] = l + w - 1;
    }
    const std::int32_t s = bins + 1;
    auto at = [&](int i, int j, int k) { return (i * s + j) * s + k; };
    const int a0 = lo[m][0], a1 = lo[m][1], a2 = lo[m][2], z0 = hi[m][0] + 1, z1 = hi[m][1] + 1, z2 = hi[m][2] + 1;
    corner[m] = {at(z0, z1, z2), at(a0, z1, z2), at(z0, a1, z2), at(z0, z1, a2),
                 at(a0, a1, z2), at(a0, z1, a2), at(z0, a1, a2), at(a0, a1, a2)};
    mean_pos[m] = mean_neg[m] = 0.0f;
    weight_pos[m] = weight_neg[m] = 0.0f;
    parity[m] = 0.0f;
    threshold[m] = 0.0f;
  }

  /// h_m(f): +1 when f is closer to the positive mean, -1 when closer to the negative one, 0 when the
  /// weak classifier has not seen both classes or its means coincide.
  int weakOutput(int m, float f) const { return static_cast<int>(parity[m]) * (f > threshold[m] ? 1 : -1); }
  /// The decision rule from the class means: threshold halfway, parity the side of the positives.
  void setRule(int m) {
    const float d = mean_pos[m] - mean_neg[m];
    const bool informative = weight_pos[m] > 0.0f && weight_neg[m] > 0.0f && std::fabs(d) >= kTieEpsilon;
    parity[m] = informative ? (d > 0 ? 1.0f : -1.0f) : 0.0f;
    threshold[m] = 0.5f * (mean_pos[m] + mean_neg[m]);
  }

  /// f = box sum of weak classifier m by 8 look-ups in the summed-volume table.
  float feature(const float* t, int m) const {
    const auto& c = corner[m];
    return ((t[c[0]] - t[c[1]]) - (t[c[2]] + t[c[3]])) + ((t[c[4]] + t[c[5]]) + (t[c[6]] - t[c[7]]));
  }
  void features(const ColorHistogram& h, float* out) const {
    const float* t = h.summedVolumeTable().data();
    for (int m = 0; m < M; ++m) out[m] = feature(t, m);
  }

  void train(const std::vector<const ColorHistogram*>& samples, const std::vector<int>& labels, int negatives);
  void replaceWorst();
};

void OnlineColorClassifier::Impl::train(const std::vector<const ColorHistogram*>& samples,
                                        const std::vector<int>& labels, int negatives) {
  const std::size_t ns = samples.size();
  // Forget old evidence (relatively: new evidence weighs more).
  gain /= 1.0 - 1.0 / kMemory;
  if (gain > 1e6) {
    const float r = static_cast<float>(1.0 / gain);
    for (float& v : wrong) v *= r;
    for (float& v : total) v *= r;
    gain = 1.0;
  }

  // 1. Feature values, once per sample and weak classifier.
  feat.resize(ns * static_cast<std::size_t>(M));
  for (std::size_t s = 0; s < ns; ++s) features(*samples[s], feat.data() + s * M);


  // 2. Every weak classifier learns its class means from every sample; the negatives of a frame
  //    together weigh as much as its positive.
  const float neg_w = negatives > 0 ? 1.0f / static_cast<float>(negatives) : 1.0f;
  const float cap = static_cast<float>(kMemory);
  for (std::size_t s = 0; s < ns; ++s) {
    const float* f = feat.data() + s * M;
    if (labels[s] > 0) {
      for (int m = 0; m < M; ++m) {
        weight_pos[m] = std::min(weight_pos[m] + 1.0f, cap);
        mean_pos[m] += (f[m] - mean_pos[m]) / weight_pos[m];
      }
    } else {
      for (int m = 0; m < M; ++m) {
        weight_neg[m] = std::min(weight_neg[m] + neg_w, cap);
        mean_neg[m] += neg_w * (f[m] - mean_neg[m]) / weight_neg[m];
      }
    }
  }
  for (int m = 0; m < M; ++m) setRule(m);

  // 3. Online boosting, sample by sample: each selector updates the errors of all weak classifiers
  //    with the sample's importance, takes the best one not taken by an earlier selector, and passes
  //    the sample on with its importance raised (wrong) or lowered (correct).
  miss.assign(ns * static_cast<std::size_t>(Mp), 0.0f);
  penalty.assign(ns * static_cast<std::size_t>(Mp), std::numeric_limits<float>::infinity());  // padding
  lambda.resize(ns);
  lambda0.resize(ns);
  for (std::size_t s = 0; s < ns; ++s) {
    const float* f = feat.data() + s * M;
    float* ms = miss.data() + s * Mp;
    const float yf = static_cast<float>(labels[s]);
    for (int m = 0; m < M; ++m) {  // 0 correct, 1 wrong, 0.5 no information (h = 0)
      const float h = parity[m] * (f[m] > threshold[m] ? 1.0f : -1.0f);
      ms[m] = 0.5f - 0.5f * h * yf;
    }
    std::fill(penalty.begin() + static_cast<std::ptrdiff_t>(s * Mp),
              penalty.begin() + static_cast<std::ptrdiff_t>(s * Mp + M), 0.0f);
    lambda0[s] = labels[s] > 0 ? static_cast<double>(std::max(negatives, 1)) : 1.0;
    lambda[s] = lambda0[s];
  }
  // Step (s, n) needs (s, n-1) (the importance) and (s-1, n) (selector n's errors): the steps of one
  // anti-diagonal s + n = t are independent, so they run back to back and the CPU overlaps them. Each
  // selector still sees the samples in order, so the result is that of the plain double loop.
  const int nsi = static_cast<int>(ns);
  for (int t = 0; t < nsi + S - 1; ++t) {
    for (int si = std::max(0, t - S + 1); si <= std::min(nsi - 1, t); ++si) {
      const int n = t - si;
      const std::size_t s = static_cast<std::size_t>(si);
      float* wr = wrong.data() + static_cast<std::size_t>(n) * Mp;
      float* pen = penalty.data() + s * Mp;
      const float* ms = miss.data() + s * Mp;
      const float lam = static_cast<float>(lambda[s] * gain);
      total[n] += lam;
      const int best_m = accumulateArgmin(wr, ms, pen, Mp, lam);
      pen[best_m] = std::numeric_limits<float>::infinity();
      const double e = std::clamp(static_cast<double>(wr[best_m]) / total[n], 1e-3, 0.5 - 1e-6);
      selected[n] = best_m;
      error[n] = e;
      double l = lambda[s];
      if (ms[best_m] == 0.0f)  // h == y
        l *= 1.0 / (2.0 * (1.0 - e));
      else
        l *= 1.0 / (2.0 * e);
      lambda[s] = std::clamp(l, kLambdaMin * lambda0[s], kLambdaMax * lambda0[s]);
    }
  }
  for (int n = 0; n < S; ++n) alpha[n] = 0.5 * std::log((1.0 - error[n]) / error[n]);
}

void OnlineColorClassifier::Impl::replaceWorst() {
  // Worst = largest error in the first selector (which sees every sample with its initial,
  // class-balanced importance); selected weak classifiers are kept.
  std::vector<char> keep(M, 0);
  for (int m : selected)
    if (m >= 0) keep[m] = 1;
  for (int r = 0; r < opt.replace_per_update; ++r) {
    int worst = -1;
    float worst_v = -1.0f;
    for (int m = 0; m < M; ++m)
      if (!keep[m] && wrong[m] > worst_v) {
        worst_v = wrong[m];
        worst = m;
      }
    if (worst < 0) return;
    keep[worst] = 1;
    drawBox(worst);
    // A new weak classifier starts at chance with as much evidence as the others.
    for (int n = 0; n < S; ++n) wrong[static_cast<std::size_t>(n) * Mp + worst] = 0.5f * total[n];
  }
}

OnlineColorClassifier::OnlineColorClassifier(const ColorClassifierOptions& options, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(options, seed)) {}
OnlineColorClassifier::~OnlineColorClassifier() = default;
OnlineColorClassifier::OnlineColorClassifier(OnlineColorClassifier&&) noexcept = default;
OnlineColorClassifier& OnlineColorClassifier::operator=(OnlineColorClassifier&&) noexcept = default;

void OnlineColorClassifier::update(const ColorHistogram& positive, const std::vector<const ColorHistogram*>& negatives) {
  if (!impl_) return;
  Impl& im = *impl_;
  std::vector<const ColorHistogram*> samples;
  std::vector<int> labels;
  samples.reserve(negatives.size() + 1);
  labels.reserve(negatives.size() + 1);
  auto add = [&](const ColorHistogram* h, int y) {
    if (h == nullptr || h->empty()) return;
    if (h->bins() != im.bins)
      throw Error("color_classifier", "histogram has " + std::to_string(h->bins()) + " bins, the classifier " +
                                          std::to_string(im.bins));
    samples.push_back(h);
    labels.push_back(y);
  };
  add(&positive, 1);
  for (const ColorHistogram* h : negatives) add(h, -1);
  if (samples.empty()) return;
  const int n_neg = static_cast<int>(std::count(labels.begin(), labels.end(), -1));
  im.train(samples, labels, n_neg);
  im.replaceWorst();
  ++updates_;
}

double OnlineColorClassifier::confidence(const ColorHistogram& sample) const {
  if (!impl_ || updates_ == 0 || sample.empty()) return 0.0;
  const Impl& im = *impl_;
  if (sample.bins() != im.bins)
    throw Error("color_classifier", "histogram has " + std::to_string(sample.bins()) + " bins, the classifier " +
                                        std::to_string(im.bins));
  double sum = 0.0, norm = 0.0;
  for (int n = 0; n < im.S; ++n) {
    const int m = im.selected[n];
    if (m < 0) continue;
    const float f = im.feature(sample.summedVolumeTable().data(), m);
    sum += im.alpha[n] * im.weakOutput(m, f);
    norm += im.alpha[n];
  }
  return norm > 0.0 ? std::clamp(sum / norm, -1.0, 1.0) : 0.0;
}

std::vector<OnlineColorClassifier::Feature> OnlineColorClassifier::topFeatures(std::size_t n) const {
  std::vector<Feature> out;
  if (!impl_ || updates_ == 0) return out;
  const Impl& im = *impl_;
  for (int s = 0; s < im.S; ++s) {
    const int m = im.selected[s];
    if (m < 0) continue;
    Feature f;
    f.lo = im.lo[m];
    f.hi = im.hi[m];
    f.alpha = im.alpha[s];
    out.push_back(f);
  }
  std::stable_sort(out.begin(), out.end(), [](const Feature& a, const Feature& b) { return a.alpha > b.alpha; });
  if (out.size() > n) out.resize(n);
  return out;
}

}  // namespace track
}  // namespace rgbd_people
