// Matching signatures (thesis 4.1.5, 4.1.7) and the gallery of training frames (4.1.8): the
// per-joint Euclidean / Hamming distances, the baselines' Bhattacharyya and keypoint-ratio scores,
// the subject ranking (brute force or an exact pruned search) and the binary gallery file
// (docs/reid-gallery-format.md).
#include "rgbd_people/reid/matching.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <opencv2/core.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"

namespace rgbd_people::reid {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int rowType(Metric metric) { return metric == Metric::Hamming ? CV_8U : CV_32F; }

// ---- tight kernels ------------------------------------------------------------------------

// Squared Euclidean distance of two float rows; eight partial sums so that the compiler can keep
// them in vector registers (no -ffast-math needed).
inline float squaredL2(const float* a, const float* b, int n) {
  float s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0;
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const float d0 = a[i] - b[i], d1 = a[i + 1] - b[i + 1], d2 = a[i + 2] - b[i + 2], d3 = a[i + 3] - b[i + 3];
    const float d4 = a[i + 4] - b[i + 4], d5 = a[i + 5] - b[i + 5], d6 = a[i + 6] - b[i + 6], d7 = a[i + 7] - b[i + 7];
    s0 += d0 * d0;
    s1 += d1 * d1;
    s2 += d2 * d2;
    s3 += d3 * d3;
    s4 += d4 * d4;
    s5 += d5 * d5;
    s6 += d6 * d6;
    s7 += d7 * d7;
  }
  float s = ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7));
  for (; i < n; ++i) {
    const float d = a[i] - b[i];
    s += d * d;
  }
  return s;
}

// Bits that differ between two byte rows. Compiled twice on x86: with the POPCNT instruction
// (picked at run time when the CPU has it, ~6x faster than the portable bit tricks) and without.
template <int Variant>
inline int hammingBitsImpl(const std::uint8_t* a, const std::uint8_t* b, int n) {
  int bits = 0, i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t x, y;
    std::memcpy(&x, a + i, 8);
    std::memcpy(&y, b + i, 8);
    bits += __builtin_popcountll(x ^ y);
  }
  for (; i < n; ++i) bits += __builtin_popcount(unsigned(a[i] ^ b[i]));
  return bits;
}

// Summed Hamming bits over `joints` rows valid in `gvalid`, stopping once above `bound`.
template <int Variant>
inline double hammingJointsImpl(const cv::Mat& P, const cv::Mat& G, const std::uint8_t* gvalid, const int* joints,
                                int count, double bound, int& used) {
  double acc = 0.0;
  for (int k = 0; k < count; ++k) {
    const int j = joints[k];
    if (!gvalid[j]) continue;
    ++used;
    acc += hammingBitsImpl<Variant>(P.ptr<std::uint8_t>(j), G.ptr<std::uint8_t>(j), P.cols);
    if (acc > bound) return acc;
  }
  return acc;
}

using HammingJoints = double (*)(const cv::Mat&, const cv::Mat&, const std::uint8_t*, const int*, int, double, int&);

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("popcnt"))) double hammingJointsPopcnt(const cv::Mat& P, const cv::Mat& G,
                                                             const std::uint8_t* gvalid, const int* joints, int count,
                                                             double bound, int& used) {
  return hammingJointsImpl<1>(P, G, gvalid, joints, count, bound, used);
}
HammingJoints pickHammingJoints() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("popcnt")) return &hammingJointsPopcnt;
  return &hammingJointsImpl<0>;
}
#else
HammingJoints pickHammingJoints() { return &hammingJointsImpl<0>; }
#endif
const HammingJoints hammingJoints = pickHammingJoints();

// ---- checks ---------------------------------------------------------------------------------

// Throws Error("reid", ...) when two signatures cannot be compared.
void checkComparable(const Signature& p, const Signature& g) {
  if (p.method != g.method)
    throw Error("reid", "cannot compare a '" + p.method + "' signature with a '" + g.method + "' one");
  if (p.metric != g.metric || p.per_joint != g.per_joint)
    throw Error("reid", "signatures of '" + p.method + "' disagree on the metric or the per-joint layout");
  for (const Signature* s : {&p, &g}) {
    if (s->valid.size() != std::size_t(s->rows.rows))
      throw Error("reid", "signature of '" + s->method + "': " + std::to_string(s->valid.size()) +
                              " validity flags for " + std::to_string(s->rows.rows) + " rows");
    if (s->rows.rows > 0 && (s->rows.type() != rowType(s->metric)))
      throw Error("reid", "signature of '" + s->method + "': rows must be " +
                              (s->metric == Metric::Hamming ? "CV_8U" : "CV_32F") + " single-channel");
    if (s->per_joint) {
      if (std::size_t(s->rows.rows) != Skeleton::jointCount(s->set))
        throw Error("reid", "signature of '" + s->method + "': " + std::to_string(s->rows.rows) +
                                " rows for a skeleton of " + std::to_string(Skeleton::jointCount(s->set)) + " joints");
      if (s->state.size() != std::size_t(s->rows.rows))
        throw Error("reid", "signature of '" + s->method + "': " + std::to_string(s->state.size()) +
                                " joint states for " + std::to_string(s->rows.rows) + " rows");
    }
  }
  if (p.per_joint && p.set != g.set)
    throw Error("reid", "signatures of '" + p.method + "' use different skeleton joint sets");
  const bool keypoints = p.metric == Metric::KeypointRatio;
  if (keypoints && (p.rows.rows == 0 || g.rows.rows == 0)) return;  // nothing to match: no size to agree on
  if (!keypoints && p.rows.rows != g.rows.rows)
    throw Error("reid", "signatures of '" + p.method + "' have " + std::to_string(p.rows.rows) + " and " +
                            std::to_string(g.rows.rows) + " rows");
  if (p.rows.cols != g.rows.cols)
    throw Error("reid", "signatures of '" + p.method + "' have rows of " + std::to_string(p.rows.cols) + " and " +
                            std::to_string(g.rows.cols) + " values");
}

// ---- per-joint methods ----------------------------------------------------------------------

// signatureJoints() of both sets, with and without hands and feet, computed once.
const std::vector<int>& jointSubset(JointSet set, bool no_hands_feet) {
  static const std::vector<int> subsets[2][2] = {
      {signatureJoints(JointSet::Kinect20, false), signatureJoints(JointSet::Kinect20, true)},
      {signatureJoints(JointSet::Nite15, false), signatureJoints(JointSet::Nite15, true)}};
  return subsets[set == JointSet::Kinect20 ? 0 : 1][no_hands_feet ? 1 : 0];
}

// The probe side of a per-joint comparison, computed once per probe: the (All Joints substituted)
// signature and the joints it offers (in the signature's joint subset, valid, Tracked for tj).
struct PreparedProbe {
  Signature substituted;
  const Signature* sig = nullptr;
  int joints[32];
  int count = 0;
};

void prepareProbe(const Signature& probe, const ReidOptions& options, PreparedProbe& out) {
  const bool aj = options.matching == JointMatching::AllJoints;
  if (aj) {
    out.substituted = allJointsSubstitution(probe);
    out.sig = &out.substituted;
  } else {
    out.sig = &probe;
  }
  out.count = 0;
  for (int j : jointSubset(probe.set, options.no_hands_feet)) {
    if (j >= out.sig->rows.rows || !out.sig->valid[std::size_t(j)]) continue;
    if (!aj && out.sig->state[std::size_t(j)] != JointState::Tracked) continue;
    if (out.count < 32) out.joints[out.count++] = j;
  }
}

// Summed squared L2 (or Hamming bits) over the joints valid in the gallery signature too. Stops
// early, returning a value > bound, as soon as the partial sum exceeds `bound` (the pruned search;
// kInf never stops). `used` receives the number of joints compared (0: not comparable).
double jointSum(const PreparedProbe& p, const Signature& g, double bound, int& used) {
  const cv::Mat& P = p.sig->rows;
  const cv::Mat& G = g.rows;
  const std::uint8_t* gvalid = g.valid.data();
  used = 0;
  if (p.sig->metric == Metric::Hamming) return hammingJoints(P, G, gvalid, p.joints, p.count, bound, used);
  const int cols = P.cols;
  double acc = 0.0;
  for (int k = 0; k < p.count; ++k) {
    const int j = p.joints[k];
    if (!gvalid[j]) continue;
    ++used;
    acc += double(squaredL2(P.ptr<float>(j), G.ptr<float>(j), cols));
    if (acc > bound) return acc;
  }
  return acc;
}

// The metric's distance from the joint sum.
double fromJointSum(Metric metric, double sum, int used) {
  if (used == 0) return kInf;
  return metric == Metric::Hamming ? sum : std::sqrt(sum);
}

// ---- baselines ------------------------------------------------------------------------------

// Mean Bhattacharyya distance sqrt(1 - sum sqrt(p q)) of the rows valid (and non-empty) in both.
double bhattacharyya(const Signature& p, const Signature& g) {
  double total = 0.0;
  int used = 0;
  const int cols = p.rows.cols;
  for (int r = 0; r < p.rows.rows; ++r) {
    if (!p.valid[std::size_t(r)] || !g.valid[std::size_t(r)]) continue;
    const float* a = p.rows.ptr<float>(r);
    const float* b = g.rows.ptr<float>(r);
    double sa = 0, sb = 0, bc = 0;
    for (int i = 0; i < cols; ++i) {
      sa += a[i];
      sb += b[i];
      const double ab = double(a[i]) * double(b[i]);
      if (ab > 0) bc += std::sqrt(ab);
    }
    if (!(sa > 0) || !(sb > 0)) continue;
    bc /= std::sqrt(sa * sb);
    total += std::sqrt(std::max(0.0, 1.0 - bc));
    ++used;
  }
  return used == 0 ? kInf : total / used;
}

// 1 / (1 + probe descriptors whose nearest gallery descriptor passes Lowe's ratio test against
// the second nearest: d1 < ratio d2).
double keypointRatio(const Signature& p, const Signature& g, double ratio) {
  int matches = 0;
  const int cols = p.rows.cols;
  const double r2 = ratio * ratio;
  for (int i = 0; i < p.rows.rows; ++i) {
    if (!p.valid[std::size_t(i)]) continue;
    const float* a = p.rows.ptr<float>(i);
    float d1 = std::numeric_limits<float>::infinity(), d2 = d1;
    for (int k = 0; k < g.rows.rows; ++k) {
      if (!g.valid[std::size_t(k)]) continue;
      const float d = squaredL2(a, g.rows.ptr<float>(k), cols);
      if (d < d1) {
        d2 = d1;
        d1 = d;
      } else if (d < d2) {
        d2 = d;
      }
    }
    if (std::isfinite(d2) && double(d1) < r2 * double(d2)) ++matches;
  }
  return 1.0 / (1.0 + matches);
}

// Distance of two signatures already checked comparable; per-joint probes prepared.
double baselineDistance(const Signature& p, const Signature& g, const ReidOptions& options) {
  if (p.metric == Metric::Bhattacharyya) return bhattacharyya(p, g);
  if (p.metric == Metric::KeypointRatio) return keypointRatio(p, g, options.keypoint_ratio);
  throw Error("reid", "signature of '" + p.method + "': metric " + toString(p.metric) + " needs per-joint rows");
}

// A problem with a signature's own content ("" when fine): finite values, histogram values >= 0,
// states in range.
std::string contentProblem(const Signature& s) {
  if (s.rows.rows > 0 && s.rows.channels() != 1) return "rows must be single-channel";
  if (s.rows.rows > 0 && s.rows.depth() == CV_32F) {
    if (!cv::checkRange(s.rows)) return "rows hold NaN or infinite values";
    if (s.metric == Metric::Bhattacharyya) {
      double lo = 0, hi = 0;
      cv::minMaxLoc(s.rows, &lo, &hi);
      if (lo < 0) return "histogram rows hold negative values";
    }
  }
  for (JointState st : s.state)
    if (std::uint8_t(st) > std::uint8_t(JointState::Tracked)) return "joint state out of range";
  return "";
}

}  // namespace

double signatureDistance(const Signature& probe, const Signature& gallery, const ReidOptions& options) {
  checkComparable(probe, gallery);
  if (!probe.per_joint) return baselineDistance(probe, gallery, options);
  if (probe.metric != Metric::L2 && probe.metric != Metric::Hamming)
    throw Error("reid", "signature of '" + probe.method + "': per-joint rows need the l2 or hamming metric");
  PreparedProbe p;
  prepareProbe(probe, options, p);
  int used = 0;
  const double sum = jointSum(p, gallery, kInf, used);
  return fromJointSum(probe.metric, sum, used);
}

// ---- gallery --------------------------------------------------------------------------------

// What rank() needs besides the signatures, built once after the last add(): the subjects and the
// subject slot of every frame.
struct Gallery::Index {
  std::vector<int> subjects;  // increasing
  std::vector<int> slot;      // per signature: position of its subject in `subjects`
};

Gallery::Gallery(ReidOptions options) : options_(std::move(options)) { options_.validate(); }

void Gallery::add(Signature signature) {
  const std::string what = "gallery signature " + std::to_string(signatures_.size());
  if (signature.person < 0)
    throw Error("reid", what + ": person must be >= 0 (got " + std::to_string(signature.person) + ")");
  if (signature.method != options_.method)
    throw Error("reid", what + ": method '" + signature.method + "' in a gallery of '" + options_.method + "'");
  // Comparable with itself checks the layout; with the first frame, the consistency of the gallery.
  checkComparable(signature, signatures_.empty() ? signature : signatures_.front());
  if (!signature.per_joint && signature.metric != Metric::Bhattacharyya && signature.metric != Metric::KeypointRatio)
    throw Error("reid", what + ": metric " + std::string(toString(signature.metric)) + " needs per-joint rows");
  if (signature.per_joint && signature.metric != Metric::L2 && signature.metric != Metric::Hamming)
    throw Error("reid", what + ": per-joint rows need the l2 or hamming metric");
  const std::string problem = contentProblem(signature);
  if (!problem.empty()) throw Error("reid", what + ": " + problem);
  if (!signature.rows.isContinuous()) signature.rows = signature.rows.clone();
  signatures_.push_back(std::move(signature));
  std::atomic_store(&index_, std::shared_ptr<Index>());
}

std::vector<int> Gallery::subjects() const {
  std::vector<int> ids;
  ids.reserve(signatures_.size());
  for (const Signature& s : signatures_) ids.push_back(s.person);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::vector<SubjectMatch> Gallery::rank(const Signature& probe) const {
  if (signatures_.empty()) return {};
  checkComparable(probe, signatures_.front());
  {
    const std::string problem = contentProblem(probe);
    if (!problem.empty()) throw Error("reid", "probe signature: " + problem);
  }
  std::shared_ptr<Index> index = std::atomic_load(&index_);
  if (!index) {
    auto built = std::make_shared<Index>();
    built->subjects = subjects();
    built->slot.reserve(signatures_.size());
    for (const Signature& s : signatures_)
      built->slot.push_back(int(std::lower_bound(built->subjects.begin(), built->subjects.end(), s.person) -
                                built->subjects.begin()));
    std::atomic_store(&index_, built);
    index = built;
  }

  std::vector<SubjectMatch> out(index->subjects.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].person = index->subjects[k];
    out[k].distance = kInf;
  }
  const std::size_t n = signatures_.size();
  if (probe.per_joint) {
    if (probe.metric != Metric::L2 && probe.metric != Metric::Hamming)
      throw Error("reid", "signature of '" + probe.method + "': per-joint rows need the l2 or hamming metric");
    PreparedProbe p;
    prepareProbe(probe, options_, p);
    // "index": the exact pruned search (a frame stops adding joints once it is worse than its
    // subject's best so far); same result as brute force. A FLANN kd-tree / LSH does not pay here
    // (docs/reid-gallery-format.md, "Searching a gallery").
    const bool pruned = options_.search == GallerySearch::Index ||
                        (options_.search == GallerySearch::Auto && n > std::size_t(options_.knn_min_gallery));
    // best[k]: the smallest joint sum of subject k so far (the pruning bound).
    std::vector<double> best(out.size(), kInf);
    if (p.count > 0) {
      for (std::size_t i = 0; i < n; ++i) {
        const int k = index->slot[i];
        int used = 0;
        const double sum = jointSum(p, signatures_[i], pruned ? best[std::size_t(k)] : kInf, used);
        if (used > 0 && sum < best[std::size_t(k)]) {
          best[std::size_t(k)] = sum;
          out[std::size_t(k)].index = i;
        }
      }
    }
    for (std::size_t k = 0; k < out.size(); ++k) out[k].distance = fromJointSum(probe.metric, best[k], 1);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = std::size_t(index->slot[i]);
      const double d = baselineDistance(probe, signatures_[i], options_);
      if (d < out[k].distance) {
        out[k].distance = d;
        out[k].index = i;
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const SubjectMatch& a, const SubjectMatch& b) {
    if (a.distance != b.distance) return a.distance < b.distance;
    return a.person < b.person;
  });
  return out;
}

// ---- gallery file (docs/reid-gallery-format.md) ---------------------------------------------

namespace {

constexpr char kMagic[8] = {'R', 'G', 'B', 'D', 'P', 'G', 'A', 'L'};
constexpr std::uint32_t kVersion = 1;
// Bytes of a signature record before its validity flags, states and rows.
constexpr std::size_t kRecordHeader = 1 + 1 + 1 + 1 + 4 + 4 + 8 + 8 + 4 + 4 + 4;

void putU8(std::string& out, std::uint8_t v) { out.push_back(char(v)); }
void putU32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(char((v >> (8 * i)) & 0xFF));
}
void putU64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(char((v >> (8 * i)) & 0xFF));
}
void putF64(std::string& out, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  putU64(out, bits);
}

// Reads little-endian fields from a buffer; every read checks the bytes left.
class Reader {
 public:
  Reader(const std::string& bytes, const std::string& source) : data_(bytes), source_(source) {}
  std::size_t left() const { return data_.size() - pos_; }
  [[noreturn]] void fail(const std::string& problem) const { throw Error(source_, problem); }
  void need(std::size_t n, const char* what) const {
    if (n > left())
      fail(std::string("truncated: ") + what + " needs " + std::to_string(n) + " bytes but " + std::to_string(left()) +
           " remain at offset " + std::to_string(pos_));
  }
  const char* take(std::size_t n, const char* what) {
    need(n, what);
    const char* p = data_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::uint8_t u8(const char* what) { return std::uint8_t(*take(1, what)); }
  std::uint32_t u32(const char* what) {
    const char* p = take(4, what);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(std::uint8_t(p[i])) << (8 * i);
    return v;
  }
  std::uint64_t u64(const char* what) {
    const char* p = take(8, what);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(std::uint8_t(p[i])) << (8 * i);
    return v;
  }
  double f64(const char* what) {
    const std::uint64_t bits = u64(what);
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::string& data_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

// ReidOptions as "key=value" lines (visit() order) and back.
struct OptionWriter {
  std::string text;
  template <class T>
  void operator()(const char* key, const T& value, const char*, const char*, const char*) {
    std::ostringstream os;
    os.precision(17);
    if constexpr (std::is_same_v<T, bool>)
      os << (value ? "true" : "false");
    else if constexpr (std::is_enum_v<T>)
      os << enumName(value);  // by name, as the string options were written before they were enums
    else
      os << value;
    text += std::string(key) + "=" + os.str() + "\n";
  }
};

struct OptionReader {
  std::string key, value;
  bool found = false;
  std::string problem;
  template <class T>
  void operator()(const char* name, T& target, const char*, const char*, const char*) {
    if (key != name) return;
    found = true;
    if constexpr (std::is_same_v<T, std::string>) {
      target = value;
    } else if constexpr (std::is_enum_v<T>) {
      if (!enumFromName(value, target)) problem = "must be one of " + enumChoices<T>();
    } else if constexpr (std::is_same_v<T, bool>) {
      if (value == "true") target = true;
      else if (value == "false") target = false;
      else problem = "must be true or false";
    } else {
      std::istringstream is(value);
      T v{};
      is >> v;
      if (!is || !is.eof() || value.empty()) problem = "not a number";
      else if constexpr (std::is_floating_point_v<T>) {
        if (!std::isfinite(v)) problem = "not a finite number";
        else target = v;
      } else {
        target = v;
      }
    }
  }
};

ReidOptions parseOptions(const std::string& text, const Reader& in) {
  ReidOptions options;
  std::size_t start = 0;
  int line_no = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (line.empty()) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) in.fail("options line " + std::to_string(line_no) + " has no '=': '" + printableExcerpt(line) + "'");
    OptionReader r;
    r.key = line.substr(0, eq);
    r.value = line.substr(eq + 1);
    options.visit(r);
    if (!r.found) in.fail("options line " + std::to_string(line_no) + ": unknown key '" + printableExcerpt(r.key) + "'");
    if (!r.problem.empty()) in.fail("option " + r.key + ": " + r.problem + " ('" + printableExcerpt(r.value) + "')");
  }
  try {
    options.validate();
  } catch (const Error& e) {
    in.fail("options: " + std::string(e.what()));
  }
  return options;
}

}  // namespace

void Gallery::save(const std::string& path) const {
  std::string out(kMagic, kMagic + 8);
  putU32(out, kVersion);
  OptionWriter w;
  ReidOptions options = options_;
  options.visit(w);
  putU32(out, std::uint32_t(w.text.size()));
  out += w.text;
  putU64(out, signatures_.size());
  for (const Signature& s : signatures_) {
    putU8(out, std::uint8_t(s.metric));
    putU8(out, s.per_joint ? 1 : 0);
    putU8(out, s.set == JointSet::Kinect20 ? 0 : 1);
    putU8(out, s.rows.depth() == CV_32F ? 1 : 0);
    putU32(out, std::uint32_t(std::int32_t(s.person)));
    putU32(out, std::uint32_t(std::int32_t(s.sequence)));
    putU64(out, std::uint64_t(s.frame));
    putF64(out, s.stamp);
    putU32(out, std::uint32_t(s.rows.rows));
    putU32(out, std::uint32_t(s.rows.cols));
    putU32(out, std::uint32_t(s.state.size()));
    for (std::uint8_t v : s.valid) putU8(out, v ? 1 : 0);
    for (JointState st : s.state) putU8(out, std::uint8_t(st));
    if (s.rows.rows == 0) continue;
    const std::size_t elem = s.rows.elemSize();
    for (int r = 0; r < s.rows.rows; ++r) {
      const std::uint8_t* p = s.rows.ptr<std::uint8_t>(r);
      if (elem == 1) {
        out.append(reinterpret_cast<const char*>(p), std::size_t(s.rows.cols));
      } else {
        for (int c = 0; c < s.rows.cols; ++c) {
          std::uint32_t bits;
          std::memcpy(&bits, p + 4 * c, 4);
          putU32(out, bits);
        }
      }
    }
  }
  writeFileAtomic(path, out);
}

Gallery Gallery::load(const std::string& path) { return parse(readFile(path), path); }

Gallery Gallery::parse(const std::string& bytes, const std::string& source) {
  Reader in(bytes, source);
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0) in.fail("not a gallery file (no RGBDPGAL magic)");
  in.take(8, "magic");
  const std::uint32_t version = in.u32("version");
  if (version != kVersion)
    in.fail("gallery format version " + std::to_string(version) + " (this build reads " + std::to_string(kVersion) + ")");
  const std::uint32_t text_size = in.u32("options size");
  const char* text = in.take(text_size, "options text");
  Gallery gallery(parseOptions(std::string(text, text_size), in));
  const std::uint64_t count = in.u64("signature count");
  if (count > in.left() / kRecordHeader)
    in.fail("header says " + std::to_string(count) + " signatures but only " + std::to_string(in.left()) + " bytes follow");
  gallery.signatures_.reserve(std::size_t(count));
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::string what = "signature " + std::to_string(i);
    Signature s;
    s.method = gallery.options_.method;
    const std::uint8_t metric = in.u8("metric");
    if (metric > std::uint8_t(Metric::KeypointRatio)) in.fail(what + ": unknown metric " + std::to_string(metric));
    s.metric = Metric(metric);
    const std::uint8_t per_joint = in.u8("per-joint flag"), set = in.u8("joint set"), type = in.u8("row type");
    if (per_joint > 1 || set > 1 || type > 1) in.fail(what + ": per-joint flag, joint set or row type out of range");
    s.per_joint = per_joint == 1;
    s.set = set == 0 ? JointSet::Kinect20 : JointSet::Nite15;
    s.person = int(std::int32_t(in.u32("person")));
    s.sequence = int(std::int32_t(in.u32("sequence")));
    s.frame = std::int64_t(in.u64("frame"));
    s.stamp = in.f64("stamp");
    if (!std::isfinite(s.stamp)) in.fail(what + ": stamp is not finite");
    const std::uint32_t rows = in.u32("rows"), cols = in.u32("columns"), states = in.u32("state count");
    const std::size_t elem = type == 1 ? 4 : 1;
    if (rows > in.left() || states > in.left() || (rows > 0 && cols > in.left() / rows / elem) || rows > (1u << 30) ||
        cols > (1u << 30))
      in.fail(what + ": " + std::to_string(rows) + " x " + std::to_string(cols) + " rows and " + std::to_string(states) +
              " states do not fit in the " + std::to_string(in.left()) + " bytes left");
    if (states != 0 && states != rows) in.fail(what + ": " + std::to_string(states) + " states for " + std::to_string(rows) + " rows");
    const char* valid = in.take(rows, "validity flags");
    s.valid.resize(rows);
    for (std::uint32_t r = 0; r < rows; ++r) {
      const std::uint8_t v = std::uint8_t(valid[r]);
      if (v > 1) in.fail(what + ": validity flag " + std::to_string(v) + " (must be 0 or 1)");
      s.valid[r] = v;
    }
    const char* st = in.take(states, "joint states");
    s.state.resize(states);
    for (std::uint32_t r = 0; r < states; ++r) {
      const std::uint8_t v = std::uint8_t(st[r]);
      if (v > std::uint8_t(JointState::Tracked)) in.fail(what + ": joint state " + std::to_string(v) + " out of range");
      s.state[r] = JointState(v);
    }
    const std::size_t payload = std::size_t(rows) * cols * elem;
    const char* data = in.take(payload, "row data");
    if (rows > 0) {
      s.rows.create(int(rows), int(cols), type == 1 ? CV_32F : CV_8U);
      if (type == 1) {
        float* dst = s.rows.ptr<float>(0);
        for (std::size_t k = 0; k < std::size_t(rows) * cols; ++k) {
          std::uint32_t bits = 0;
          for (int b = 0; b < 4; ++b) bits |= std::uint32_t(std::uint8_t(data[4 * k + b])) << (8 * b);
          std::memcpy(dst + k, &bits, 4);
        }
      } else if (payload > 0) {
        std::memcpy(s.rows.data, data, payload);
      }
    } else if (cols > 0) {
      s.rows = cv::Mat(0, int(cols), type == 1 ? CV_32F : CV_8U);
    }
    try {
      gallery.add(std::move(s));
    } catch (const Error& e) {
      in.fail(e.problem());  // "gallery signature <i>: ..."
    }
  }
  if (in.left() != 0) in.fail(std::to_string(in.left()) + " bytes after the last signature");
  return gallery;
}

}  // namespace rgbd_people::reid
