// Body-part forest: features, classification and the model file (include/rgbd_people/pose/forest.h,
// docs/skeleton-model-format.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <sys/stat.h>

#include "pose/forest_impl.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"

#ifndef RGBDP_MODEL_DIR
#define RGBDP_MODEL_DIR "models"
#endif
#ifndef RGBDP_INSTALL_MODEL_DIR
#define RGBDP_INSTALL_MODEL_DIR "/usr/local/share/rgbd_people/models"
#endif

namespace rgbd_people::pose {

// ---- features ------------------------------------------------------------------------------------

float evaluateFeature(const DepthFeature& f, const cv::Mat& crop_depth, int x, int y, float background_depth) {
  if (crop_depth.type() != CV_32FC1 || crop_depth.empty())
    throw Error("depth feature", "crop depth must be a non-empty CV_32FC1 image");
  if (x < 0 || y < 0 || x >= crop_depth.cols || y >= crop_depth.rows)
    throw Error("depth feature", "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the crop");
  const float d = crop_depth.at<float>(y, x);
  if (!(d > 0) || !std::isfinite(d))
    throw Error("depth feature", "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") has no valid depth");
  return featureResponse(f.ux, f.uy, f.vx, f.vy, crop_depth.ptr<float>(0), crop_depth.step1(), crop_depth.cols,
                         crop_depth.rows, x, y, d, background_depth);
}

// ---- forest accessors ------------------------------------------------------------------------------

BodyPartForest::BodyPartForest() = default;
BodyPartForest::BodyPartForest(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

const BodyPartForest::Impl& BodyPartForest::impl() const {
  if (!impl_) throw Error("body-part forest", "the forest is empty (no model loaded)");
  return *impl_;
}

int BodyPartForest::trees() const { return impl_ ? static_cast<int>(impl_->trees.size()) : 0; }

std::size_t BodyPartForest::nodes() const {
  std::size_t n = 0;
  if (impl_)
    for (const auto& t : impl_->trees) n += t.size();
  return n;
}

const std::vector<float>& BodyPartForest::pushBack() const {
  static const std::vector<float> empty;
  return impl_ ? impl_->push_back : empty;
}

const std::string& BodyPartForest::metadata() const {
  static const std::string empty;
  return impl_ ? impl_->metadata : empty;
}

// ---- classification --------------------------------------------------------------------------------

void BodyPartForest::classify(const PersonCrop& crop, int stride, int trees, float background_depth,
                              PixelProbabilities& out) const {
  if (!impl_ || impl_->trees.empty()) throw Error("body-part forest", "the forest is empty (no model loaded)");
  if (stride < 1) throw Error("body-part forest", "stride must be >= 1");
  if (trees < 0) throw Error("body-part forest", "trees must be >= 0 (0 = all)");
  out.pixels.clear();
  if (crop.depth.empty()) {
    out.probs.create(0, kBodyClasses, CV_32F);
    return;
  }
  if (crop.depth.type() != CV_32FC1 || crop.mask.type() != CV_8UC1 || crop.mask.size() != crop.depth.size())
    throw Error("body-part forest", "crop must hold CV_32FC1 depth and a CV_8UC1 mask of the same size");
  const Impl& im = *impl_;
  const int used = (trees == 0 || trees > static_cast<int>(im.trees.size())) ? static_cast<int>(im.trees.size()) : trees;
  const int cols = crop.depth.cols, rows = crop.depth.rows;
  const float* data = crop.depth.ptr<float>(0);
  const std::size_t step = crop.depth.step1();

  // Person pixels on the stride grid.
  for (int y = 0; y < rows; y += stride) {
    const auto* m = crop.mask.ptr<std::uint8_t>(y);
    const float* d = crop.depth.ptr<float>(y);
    for (int x = 0; x < cols; x += stride)
      if (m[x] && d[x] > 0 && std::isfinite(d[x])) out.pixels.emplace_back(x, y);
  }
  out.probs.create(static_cast<int>(out.pixels.size()), kBodyClasses, CV_32F);
  const float* leaf_p = im.leaf_p.data();
  const float s = 1.0f / kOffsetScale;
  // A dense copy with one extra cell holding the background: probes outside the crop index that
  // cell without a branch (silhouette pixels would otherwise mispredict).
  std::vector<float> img(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) + 1);
  for (int y = 0; y < rows; ++y)
    std::memcpy(img.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(cols), crop.depth.ptr<float>(y),
                sizeof(float) * static_cast<std::size_t>(cols));
  const std::size_t outside = img.size() - 1;
  img[outside] = background_depth;
  const float* pix = img.data();
  const unsigned ucols = static_cast<unsigned>(cols), urows = static_cast<unsigned>(rows);
  auto at = [&](int px, int py) {
    const bool in = static_cast<unsigned>(px) < ucols && static_cast<unsigned>(py) < urows;
    const std::size_t i = static_cast<std::size_t>(static_cast<unsigned>(py) * ucols + static_cast<unsigned>(px));
    return pix[in ? i : outside];
  };
  // Pixels go through each tree in groups of kLanes, one node step per lane in turn: the lanes'
  // node -> probe -> node chains are independent, so their memory latencies overlap.
  constexpr int kLanes = 8;
  const std::size_t np = out.pixels.size();
  for (std::size_t base = 0; base < np; base += kLanes) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kLanes, np - base));
    int lx[kLanes], ly[kLanes];
    float inv[kLanes];
    float acc[kLanes][kBodyClasses] = {};
    const PackedNode* cur[kLanes];
    for (int j = 0; j < lanes; ++j) {
      lx[j] = out.pixels[base + static_cast<std::size_t>(j)].x;
      ly[j] = out.pixels[base + static_cast<std::size_t>(j)].y;
      inv[j] = s / data[static_cast<std::size_t>(ly[j]) * step + static_cast<std::size_t>(lx[j])];  // units -> px
    }
    for (int t = 0; t < used; ++t) {
      const PackedNode* nodes = im.trees[static_cast<std::size_t>(t)].data();
      for (int j = 0; j < lanes; ++j) cur[j] = nodes;
      for (bool active = true; active;) {
        active = false;
        for (int j = 0; j < lanes; ++j) {
          const PackedNode* n = cur[j];
          if (n->child < 0) continue;
          active = true;
          const int x = lx[j], y = ly[j];
          const float f = at(probeCoord(x, n->ux, inv[j]), probeCoord(y, n->uy, inv[j])) -
                          at(probeCoord(x, n->vx, inv[j]), probeCoord(y, n->vy, inv[j]));
          cur[j] = nodes + n->child + (f < n->threshold ? 0 : 1);
        }
      }
      for (int j = 0; j < lanes; ++j) {
        const float* p = leaf_p + static_cast<std::size_t>(-(cur[j]->child + 1)) * kBodyClasses;
        for (int c = 0; c < kBodyClasses; ++c) acc[j][c] += p[c];
      }
    }
    for (int j = 0; j < lanes; ++j) {
      float sum = 0;
      for (int c = 0; c < kBodyClasses; ++c) sum += acc[j][c];
      const float norm = sum > 0 ? 1.0f / sum : 0.0f;
      float* row = out.probs.ptr<float>(static_cast<int>(base) + j);
      for (int c = 0; c < kBodyClasses; ++c) row[c] = acc[j][c] * norm;
    }
  }
}

// ---- file format -----------------------------------------------------------------------------------

namespace {

constexpr char kMagic[8] = {'R', 'G', 'B', 'D', 'P', 'F', 'O', 'R'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 8 + 4 + 8;  // magic, version, payload size
constexpr std::size_t kNodeBytes = 16;
constexpr std::uint32_t kMaxTrees = 64;
constexpr std::uint32_t kMaxMetadata = 1u << 20;

std::uint32_t crc32(const char* data, std::size_t n) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ static_cast<std::uint8_t>(data[i])) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// Little-endian writers / readers (independent of the host's byte order).
void putU32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void putU64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void putI16(std::string& s, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  s.push_back(static_cast<char>(u & 0xFFu));
  s.push_back(static_cast<char>(u >> 8));
}
void putF32(std::string& s, float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  putU32(s, u);
}

class Reader {
 public:
  Reader(const std::string& bytes, std::size_t begin, std::size_t end, const std::string& source)
      : b_(bytes), pos_(begin), end_(end), source_(source) {}
  std::size_t remaining() const { return end_ - pos_; }
  void need(std::size_t n, const char* what) const {
    if (remaining() < n)
      throw Error(source_, std::string("truncated payload: ") + what + " needs " + std::to_string(n) + " bytes, " +
                               std::to_string(remaining()) + " left");
  }
  std::uint32_t u32(const char* what) {
    need(4, what);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(b_[pos_ + i])) << (8 * i);
    pos_ += 4;
    return v;
  }
  std::int16_t i16() {
    std::uint16_t v = static_cast<std::uint16_t>(static_cast<std::uint8_t>(b_[pos_]) |
                                                 (static_cast<std::uint8_t>(b_[pos_ + 1]) << 8));
    pos_ += 2;
    return static_cast<std::int16_t>(v);
  }
  float f32(const char* what) {
    const std::uint32_t u = u32(what);
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  }
  std::uint32_t rawU32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(b_[pos_ + i])) << (8 * i);
    pos_ += 4;
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(b_[pos_++]); }
  std::string str(std::size_t n) {
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }

 private:
  const std::string& b_;
  std::size_t pos_, end_;
  const std::string& source_;
};

std::uint64_t readU64(const std::string& b, std::size_t pos) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b[pos + i])) << (8 * i);
  return v;
}
std::uint32_t readU32(const std::string& b, std::size_t pos) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(b[pos + i])) << (8 * i);
  return v;
}

}  // namespace

std::uint32_t forestCrc32(const char* data, std::size_t n) { return crc32(data, n); }

std::string serializeImpl(const BodyPartForest::Impl& im) {
  std::string p;
  putU32(p, static_cast<std::uint32_t>(kBodyClasses));
  putU32(p, static_cast<std::uint32_t>(im.trees.size()));
  putU32(p, static_cast<std::uint32_t>(im.leaves()));
  for (int c = 0; c < kBodyClasses; ++c)
    putF32(p, c < static_cast<int>(im.push_back.size()) ? im.push_back[static_cast<std::size_t>(c)] : 0.0f);
  putU32(p, static_cast<std::uint32_t>(im.metadata.size()));
  p += im.metadata;
  for (const auto& t : im.trees) putU32(p, static_cast<std::uint32_t>(t.size()));
  for (const auto& t : im.trees)
    for (const PackedNode& n : t) {
      putI16(p, n.ux);
      putI16(p, n.uy);
      putI16(p, n.vx);
      putI16(p, n.vy);
      putF32(p, n.threshold);
      putU32(p, static_cast<std::uint32_t>(n.child));
    }
  p.append(reinterpret_cast<const char*>(im.leaf_q.data()), im.leaf_q.size());

  std::string out(kMagic, 8);
  putU32(out, kVersion);
  putU64(out, p.size());
  out += p;
  putU32(out, crc32(p.data(), p.size()));
  return out;
}

std::string BodyPartForest::serialize() const {
  if (!impl_ || impl_->trees.empty()) throw Error("body-part forest", "cannot serialize an empty forest");
  return serializeImpl(*impl_);
}

void BodyPartForest::save(const std::string& path) const {
  const std::string bytes = serialize();
  AtomicFile f(path);
  f.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.commit();
}

BodyPartForest BodyPartForest::load(const std::string& path) { return parse(readFile(path), path); }

BodyPartForest BodyPartForest::parse(const std::string& bytes, const std::string& source) {
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw Error(source, "not a body-part forest (magic \"RGBDPFOR\" missing)");
  if (bytes.size() < kHeaderBytes + 4)
    throw Error(source, "truncated header: " + std::to_string(bytes.size()) + " bytes");
  const std::uint32_t version = readU32(bytes, 8);
  if (version != kVersion)
    throw Error(source, "unknown forest version " + std::to_string(version) + " (this build reads " +
                            std::to_string(kVersion) + ")");
  const std::uint64_t payload = readU64(bytes, 12);
  const std::uint64_t available = bytes.size() - kHeaderBytes - 4;
  if (payload != available)
    throw Error(source, "header says " + std::to_string(payload) + " payload bytes but the file holds " +
                            std::to_string(available) + (payload > available ? " (truncated)" : ""));
  const std::uint32_t stored_crc = readU32(bytes, kHeaderBytes + static_cast<std::size_t>(payload));
  const std::uint32_t crc = crc32(bytes.data() + kHeaderBytes, static_cast<std::size_t>(payload));
  if (crc != stored_crc) throw Error(source, "CRC32 mismatch (corrupt file)");

  Reader r(bytes, kHeaderBytes, kHeaderBytes + static_cast<std::size_t>(payload), source);
  const std::uint32_t classes = r.u32("class count");
  if (classes != static_cast<std::uint32_t>(kBodyClasses))
    throw Error(source, "class count " + std::to_string(classes) + " (expected " + std::to_string(kBodyClasses) + ")");
  const std::uint32_t tree_count = r.u32("tree count");
  if (tree_count == 0 || tree_count > kMaxTrees)
    throw Error(source, "tree count " + std::to_string(tree_count) + " outside [1, " + std::to_string(kMaxTrees) + "]");
  const std::uint32_t leaves = r.u32("leaf count");
  auto impl = std::make_shared<Impl>();
  impl->push_back.resize(kBodyClasses);
  for (int c = 0; c < kBodyClasses; ++c) {
    const float z = r.f32("push-back depths");
    if (!std::isfinite(z) || z < 0 || z > 1)
      throw Error(source, "push-back depth of class " + std::to_string(c) + " is not a finite value in [0, 1] m");
    impl->push_back[static_cast<std::size_t>(c)] = z;
  }
  const std::uint32_t meta_len = r.u32("metadata length");
  if (meta_len > kMaxMetadata) throw Error(source, "metadata length " + std::to_string(meta_len) + " too large");
  r.need(meta_len, "metadata");
  impl->metadata = r.str(meta_len);

  std::vector<std::uint32_t> counts(tree_count);
  std::uint64_t total_nodes = 0;
  r.need(4ull * tree_count, "node counts");
  for (auto& c : counts) {
    c = r.rawU32();
    if (c == 0) throw Error(source, "a tree with no nodes");
    total_nodes += c;
  }
  const std::uint64_t expected = total_nodes * kNodeBytes + static_cast<std::uint64_t>(leaves) * kBodyClasses;
  if (expected != r.remaining())
    throw Error(source, "node and leaf counts need " + std::to_string(expected) + " bytes but " +
                            std::to_string(r.remaining()) + " remain");

  impl->trees.resize(tree_count);
  for (std::uint32_t t = 0; t < tree_count; ++t) {
    auto& nodes = impl->trees[t];
    nodes.resize(counts[t]);
    const std::int64_t n = counts[t];
    for (std::int64_t i = 0; i < n; ++i) {
      PackedNode& nd = nodes[static_cast<std::size_t>(i)];
      nd.ux = r.i16();
      nd.uy = r.i16();
      nd.vx = r.i16();
      nd.vy = r.i16();
      nd.threshold = r.f32("node");
      nd.child = static_cast<std::int32_t>(r.rawU32());
      const std::string where = "tree " + std::to_string(t) + " node " + std::to_string(i);
      if (nd.child >= 0) {
        if (!std::isfinite(nd.threshold)) throw Error(source, where + ": threshold is not finite");
        if (nd.child <= i || static_cast<std::int64_t>(nd.child) + 1 >= n)
          throw Error(source, where + ": child index " + std::to_string(nd.child) +
                                  " out of range or not after the node (" + std::to_string(n) + " nodes)");
      } else if (-(static_cast<std::int64_t>(nd.child) + 1) >= static_cast<std::int64_t>(leaves)) {
        throw Error(source, where + ": leaf index " + std::to_string(-(static_cast<std::int64_t>(nd.child) + 1)) +
                                " out of range (" + std::to_string(leaves) + " leaves)");
      }
    }
  }
  impl->leaf_q.resize(static_cast<std::size_t>(leaves) * kBodyClasses);
  for (std::uint32_t l = 0; l < leaves; ++l) {
    unsigned sum = 0;
    for (int c = 0; c < kBodyClasses; ++c) {
      const std::uint8_t q = r.u8();
      impl->leaf_q[static_cast<std::size_t>(l) * kBodyClasses + static_cast<std::size_t>(c)] = q;
      sum += q;
    }
    if (sum == 0) throw Error(source, "leaf " + std::to_string(l) + " has an all-zero distribution");
  }
  impl->buildLeafFloats();
  return BodyPartForest(std::move(impl));
}

// ---- shipped model ---------------------------------------------------------------------------------

std::string defaultModelPath() {
  const std::string name = "skeleton_forest.rgbf";
  if (const char* env = std::getenv("RGBDP_MODEL_DIR"); env && *env) return std::string(env) + "/" + name;
  const std::string installed = std::string(RGBDP_INSTALL_MODEL_DIR) + "/" + name;
  struct stat st {};
  if (::stat(installed.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return installed;
  return std::string(RGBDP_MODEL_DIR) + "/" + name;
}

}  // namespace rgbd_people::pose
