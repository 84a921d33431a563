// PCL's people HOG (pcl::people::HOG in PCL 1.13, derived from P. Dollar's toolbox) and the window
// of pcl::people::PersonClassifier::evaluate, written anew for this project. Every arithmetic step
// keeps PCL's float types and operation order, and on x86 the same SSE approximations (rsqrt, rcp)
// that PCL's SSE2 build uses for the gradient magnitude, so that scores agree with PCL's to float
// rounding (docs/detection-classifier.md: cross-check on the real Kinect frame).
#include "detect/pcl_hog.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rgbd_people::detect::pcl_hog {
namespace {

constexpr int kBin = 8;        // spatial cell, pixels
constexpr int kOrients = 9;    // orientation bins over 0..pi
constexpr float kClip = 0.2f;  // block-normalised values are clipped here (no renormalisation)
constexpr int kAcosSize = 25000;

// acos over [-1.01, 1.01] sampled at 25000 points, indexed by round-toward-zero of 12376 * cos:
// PCL's acosTable(); values within 1e-5 of pi map to 0 (orientation is modulo pi).
const float* acosTable() {
  static const std::vector<float> table = [] {
    std::vector<float> a(kAcosSize);
    const float step = 2.02f / static_cast<float>(kAcosSize);
    for (int i = 0; i < kAcosSize; ++i) {
      float t = static_cast<float>(i) * step - 1.01f;
      t = t < -1 ? -1 : (t > 1 ? 1 : t);
      t = static_cast<float>(std::acos(t));
      a[i] = (t <= M_PI - 1e-5f) ? t : 0;
    }
    return a;
  }();
  return table.data() + kAcosSize / 2;
}

}  // namespace

int featureCount(int width, int height) { return 4 * kOrients * (width / kBin - 2) * (height / kBin - 2); }

bool extractWindow(const cv::Mat& bgr, float height_person, float xc, float yc, int width, int height,
                   std::vector<float>& out) {
  // The box: 1/0.75 the person high, width/height of that wide, rounded as PCL rounds (float person
  // height times the window size, divided in double; integer halves of the box size).
  const int bh = static_cast<int>(std::floor(double(height_person * static_cast<float>(height)) / (0.75 * height) + 0.5));
  const int bw = static_cast<int>(std::floor(double(height_person * static_cast<float>(width)) / (0.75 * height) + 0.5));
  if (bh <= 0) return false;
  const int xmin = static_cast<int>(std::floor(double(xc - static_cast<float>(bw / 2)) + 0.5));
  const int ymin = static_cast<int>(std::floor(double(yc - static_cast<float>(bh / 2)) + 0.5));

  // PCL's resize: output (row i, col j) samples the box at (i / s_rows, j / s_cols); rows c1 = ceil
  // and f1 = floor, columns f2 and c2; a sample whose neighbours leave the box stays black. Its blend
  // (reproduced as is) weighs (row c1, col f2), (row f1, col f2) and (row f1, col c2).
  struct Tap {
    int lo = 0, hi = 0;  // floor and ceil
    float w = 0;
    bool valid = false;
  };
  const auto taps = [](int n_out, int n_in) {
    std::vector<Tap> t(n_out);
    if (n_in <= 0) return t;
    const float scale = float(n_out) / float(n_in);
    const float inv = 1 / scale;
    for (int i = 0; i < n_out; ++i) {
      const float a = inv * static_cast<float>(i);
      Tap& p = t[i];
      p.hi = static_cast<int>(std::ceil(a));
      p.lo = static_cast<int>(std::floor(a));
      p.valid = p.lo >= 0 && p.hi >= 0 && p.lo < n_in && p.hi < n_in;
      p.w = a - static_cast<float>(p.lo);
    }
    return t;
  };
  const std::vector<Tap> rows = taps(height, bh), cols = taps(width, bw);

  // Box pixel (col, row) is image pixel (col + xmin, row + ymin), black outside the image: each tap
  // resolved once to an image column (byte offset) or row pointer, or to black.
  static const std::uint8_t kBlack[3] = {0, 0, 0};
  struct Src {
    int lo = -1, hi = -1;  // image column * 3, -1 when outside
  };
  std::vector<Src> ucol(width);
  for (int j = 0; j < width; ++j) {
    const int ulo = cols[j].lo + xmin, uhi = cols[j].hi + xmin;
    ucol[j].lo = (ulo >= 0 && ulo < bgr.cols) ? 3 * ulo : -1;
    ucol[j].hi = (uhi >= 0 && uhi < bgr.cols) ? 3 * uhi : -1;
  }
  std::vector<const std::uint8_t*> vlo(height, nullptr), vhi(height, nullptr);
  for (int i = 0; i < height; ++i) {
    const int a = rows[i].lo + ymin, b = rows[i].hi + ymin;
    if (a >= 0 && a < bgr.rows) vlo[i] = bgr.ptr<std::uint8_t>(a);
    if (b >= 0 && b < bgr.rows) vhi[i] = bgr.ptr<std::uint8_t>(b);
  }
  const auto at = [](const std::uint8_t* row, int col3) { return row && col3 >= 0 ? row + col3 : kBlack; };

  static const std::vector<float> unit = [] {  // v / 255 as PCL computes it (float division)
    std::vector<float> u(256);
    for (int v = 0; v < 256; ++v) u[v] = static_cast<float>(v) / 255;
    return u;
  }();
  const std::size_t plane = static_cast<std::size_t>(width) * height;
  out.assign(3 * plane, 0.0f);
  float* r_plane = out.data();
  float* g_plane = r_plane + plane;
  float* b_plane = g_plane + plane;
  for (int j = 0; j < width; ++j) {
    if (!cols[j].valid) continue;
    const float w2 = cols[j].w;
    const Src u = ucol[j];
    for (int i = 0; i < height; ++i) {
      if (!rows[i].valid) continue;
      const float w1 = rows[i].w;
      const std::uint8_t* g1 = at(vhi[i], u.lo);  // (row c1, col f2)
      const std::uint8_t* g3 = at(vlo[i], u.lo);  // (row f1, col f2)
      const std::uint8_t* g4 = at(vlo[i], u.hi);  // (row f1, col c2)
      const std::size_t k = static_cast<std::size_t>(j) * height + i;
      float* planes[3] = {r_plane, g_plane, b_plane};
      for (int c = 0; c < 3; ++c) {
        const int ch = 2 - c;  // planes r, g, b from BGR
        const float v1 = g1[ch], v3 = g3[ch], v4 = g4[ch];
        const int v = static_cast<int>((1 - w1) * ((1 - w2) * v1 + w2 * v4) + w1 * ((1 - w2) * v3 + w2 * v4));
        planes[c][k] = unit[static_cast<std::uint8_t>(v)];
      }
    }
  }
  return true;
}

Hog::Hog(int width, int height)
    : w_(width), h_(height), hb_(height / kBin), wb_(width / kBin), nb_(hb_ * wb_) {
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
  mag_.resize(n);
  ori_.resize(n);
  hist_.resize(static_cast<std::size_t>(nb_) * kOrients);
  norm_.resize(nb_);
  blocks_.resize(static_cast<std::size_t>(nb_) * kOrients * 4);
  gx_.resize(3 * static_cast<std::size_t>(h_));
  gy_.resize(3 * static_cast<std::size_t>(h_));
  m2_.resize(3 * static_cast<std::size_t>(h_));
  o0_.resize(h_);
  o1_.resize(h_);
  m0_.resize(h_);
  m1_.resize(h_);
}

// Central differences (one-sided at the border), per channel; the channel with the largest squared
// magnitude wins (ties: r, then g); magnitude and orientation (0..pi) per pixel.
void Hog::gradMag(const float* image) {
  const float* acost = acosTable();
  const float ac_mult = 25000 / 2.02f;
  const int h = h_, w = w_;
  for (int x = 0; x < w; ++x) {
    for (int c = 0; c < 3; ++c) {
      const float* col = image + static_cast<std::size_t>(c) * w * h + static_cast<std::size_t>(x) * h;
      const float* prev = x == 0 ? col : col - h;
      const float* next = x == w - 1 ? col : col + h;
      const float r = (x == 0 || x == w - 1) ? 1.0f : 0.5f;
      float* gx = gx_.data() + c * h;
      float* gy = gy_.data() + c * h;
      float* m2 = m2_.data() + c * h;
      for (int y = 0; y < h; ++y) gx[y] = (next[y] - prev[y]) * r;
      gy[0] = (col[1] - col[0]) * 1.0f;
      for (int y = 1; y < h - 1; ++y) gy[y] = (col[y + 1] - col[y - 1]) * 0.5f;
      gy[h - 1] = (col[h - 1] - col[h - 2]) * 1.0f;
      for (int y = 0; y < h; ++y) m2[y] = gx[y] * gx[y] + gy[y] * gy[y];
    }
    float* gx = gx_.data();
    float* gy = gy_.data();
    float* m2 = m2_.data();
    for (int c = 1; c < 3; ++c)
      for (int y = 0; y < h; ++y)
        if (m2[c * h + y] > m2[y]) {
          m2[y] = m2[c * h + y];
          gx[y] = gx[c * h + y];
          gy[y] = gy[c * h + y];
        }
    float* mag = mag_.data() + static_cast<std::size_t>(x) * h;
    float* ori = ori_.data() + static_cast<std::size_t>(x) * h;
#if defined(__SSE2__)
    // PCL's SSE2 path: magnitude = rcp(min(rsqrt(m2), 1e10)), cosine = gx * rsqrt(m2), sign of gy.
    const __m128 big = _mm_set1_ps(1e10f), mult = _mm_set1_ps(ac_mult), sign = _mm_set1_ps(-0.f);
    for (int y = 0; y < h; y += 4) {
      const __m128 m = _mm_min_ps(_mm_rsqrt_ps(_mm_loadu_ps(m2 + y)), big);
      _mm_storeu_ps(mag + y, _mm_rcp_ps(m));
      __m128 g = _mm_mul_ps(_mm_mul_ps(_mm_loadu_ps(gx + y), m), mult);
      g = _mm_xor_ps(g, _mm_and_ps(_mm_loadu_ps(gy + y), sign));
      _mm_storeu_ps(gx + y, g);
    }
#else
    for (int y = 0; y < h; ++y) {
      float m = 1.0f / std::sqrt(m2[y]);
      m = m < 1e10f ? m : 1e10f;
      mag[y] = 1.0f / m;
      gx[y] = (gx[y] * m) * ac_mult;
      if (std::signbit(gy[y])) gx[y] = -gx[y];
    }
#endif
    for (int y = 0; y < h; ++y) ori[y] = acost[static_cast<int>(gx[y])];
  }
}

// Orientation histograms per 8x8 cell, each pixel spread over the two nearest orientations and
// the four nearest cells (trilinear interpolation), in PCL's pixel order.
void Hog::gradHist() {
  const int h = h_, hb = hb_, wb = wb_, nb = nb_;
  const int h0 = hb * kBin, w0 = wb * kBin;
  const float s = static_cast<float>(kBin), s_inv = 1 / s, s_inv2 = 1 / s / s;
  const float o_mult = static_cast<float>(kOrients / M_PI);
  const int o_max = kOrients * nb;
  float* H = hist_.data();
  std::fill(hist_.begin(), hist_.end(), 0.0f);
  float xb = 0, init = 0;
  for (int x = 0; x < w0; ++x) {
    // Quantise the column: lower orientation bin (times nb) and its share of the magnitude / 64.
    const float* O = ori_.data() + static_cast<std::size_t>(x) * h;
    const float* M = mag_.data() + static_cast<std::size_t>(x) * h;
    for (int i = 0; i < h0; ++i) {
      const float o = O[i] * o_mult;
      const int o0i = static_cast<int>(o);
      const float o0f = static_cast<float>(o0i);
      const int o0 = static_cast<int>(o0f * static_cast<float>(nb));
      int o1 = o0 + nb;
      if (!(o_max > o1)) o1 = 0;
      o0_[i] = o0;
      o1_[i] = o1;
      const float m = M[i] * s_inv2;
      m1_[i] = (o - o0f) * m;
      m0_[i] = m - m1_[i];
    }
    if (x == 0) {
      init = (0 + .5f) * s_inv - 0.5f;
      xb = init;
    }
    const bool has_lf = xb >= 0;
    const int xb0 = has_lf ? static_cast<int>(xb) : -1;
    const bool has_rt = xb0 < wb - 1;
    const float xd = xb - static_cast<float>(xb0);
    xb += s_inv;
    float yb = init;
    float ms[4];
    int base = 0;
    const auto weights = [&](int yb0) {
      const float yd = yb - static_cast<float>(yb0);
      yb += s_inv;
      base = xb0 * hb + yb0;
      const float xyd = xd * yd;
      ms[0] = 1 - xd - yd + xyd;
      ms[1] = yd - xyd;
      ms[2] = xd - xyd;
      ms[3] = xyd;
    };
    int y = 0;
    for (; y < kBin / 2; ++y) {  // first rows: only the cell below
      weights(-1);
      if (has_lf) {
        H[base + o0_[y] + 1] += ms[1] * m0_[y];
        H[base + o1_[y] + 1] += ms[1] * m1_[y];
      }
      if (has_rt) {
        H[base + o0_[y] + hb + 1] += ms[3] * m0_[y];
        H[base + o1_[y] + hb + 1] += ms[3] * m1_[y];
      }
    }
    for (;; ++y) {  // middle rows: cells above and below
      const int yb0 = static_cast<int>(yb);
      if (yb0 >= hb - 1) break;
      weights(yb0);
      const float a0 = m0_[y], a1 = m1_[y];
      if (has_lf) {
        H[base + o0_[y]] += ms[0] * a0;
        H[base + o0_[y] + 1] += ms[1] * a0;
        H[base + o1_[y]] += ms[0] * a1;
        H[base + o1_[y] + 1] += ms[1] * a1;
      }
      if (has_rt) {
        H[base + o0_[y] + hb] += ms[2] * a0;
        H[base + o0_[y] + hb + 1] += ms[3] * a0;
        H[base + o1_[y] + hb] += ms[2] * a1;
        H[base + o1_[y] + hb + 1] += ms[3] * a1;
      }
    }
    for (; y < h0; ++y) {  // last rows: only the cell above
      weights(static_cast<int>(yb));
      if (has_lf) {
        H[base + o0_[y]] += ms[0] * m0_[y];
        H[base + o1_[y]] += ms[0] * m1_[y];
      }
      if (has_rt) {
        H[base + o0_[y] + hb] += ms[2] * m0_[y];
        H[base + o1_[y] + hb] += ms[2] * m1_[y];
      }
    }
  }
}

// Each cell normalised by the L2 norms of the four 2x2-cell blocks it belongs to, clipped at 0.2.
void Hog::normalise() {
  const int hb = hb_, wb = wb_, nb = nb_;
  const float eps = 1e-4f / 4 / kBin / kBin / kBin / kBin;
  const float* H = hist_.data();
  float* N = norm_.data();
  std::fill(norm_.begin(), norm_.end(), 0.0f);
  for (int o = 0; o < kOrients; ++o)
    for (int x = 0; x < nb; ++x) N[x] += H[x + o * nb] * H[x + o * nb];
  for (int x = 0; x < wb - 1; ++x)
    for (int y = 0; y < hb - 1; ++y) {
      float* n = N + x * hb + y;
      *n = 1 / float(std::sqrt(n[0] + n[1] + n[hb] + n[hb + 1] + eps));
    }
  std::fill(blocks_.begin(), blocks_.end(), 0.0f);
  const std::size_t stride = static_cast<std::size_t>(nb) * kOrients;
  for (int o = 0; o < kOrients; ++o)
    for (int x = 0; x < wb; ++x) {
      const float* h1 = H + o * nb + x * hb;
      const float* n1 = N + x * hb;
      float* g[4];
      g[0] = blocks_.data() + o * nb + x * hb;
      for (int k = 1; k < 4; ++k) g[k] = g[k - 1] + stride;
      const auto put = [&](int k, int y, int back) { g[k][y] = std::min(kClip, h1[y] * n1[y - back]); };
      const bool lf = x == 0, rt = x == wb - 1;
      if (!rt) put(0, 0, 0);
      if (!lf) put(2, 0, hb);
      for (int y = 1; y < hb - 1; ++y) {
        if (!rt) {
          put(0, y, 0);
          put(1, y, 1);
        }
        if (!lf) {
          put(2, y, hb);
          put(3, y, hb + 1);
        }
      }
      if (!rt) put(1, hb - 1, 1);
      if (!lf) put(3, hb - 1, hb + 1);
    }
}

void Hog::compute(const float* image, float* descriptor) {
  gradMag(image);
  gradHist();
  normalise();
  // The inner cells only (PCL drops the border ring), normalisation-major, then column, then row.
  int k = 0;
  for (int l = 0; l < kOrients * 4; ++l)
    for (int j = 1; j < wb_ - 1; ++j)
      for (int i = 1; i < hb_ - 1; ++i) descriptor[k++] = blocks_[i + j * hb_ + static_cast<std::size_t>(l) * nb_];
}

}  // namespace rgbd_people::detect::pcl_hog
