// PCL's 3D descriptors at the skeleton joints (thesis 4.1.4): PFH, PFHRGB, FPFH, SHOT, SHOTRGB on the
// person's coloured cloud. The only PCL file of the reid room (compiled with PCL only,
// RGBDP_HAVE_PCL_REID). docs/reid-descriptors-3d.md describes the pipeline and its parameters.
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include <opencv2/imgproc.hpp>
#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/pfh.h>
#include <pcl/features/pfhrgb.h>
#include <pcl/features/shot.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "../reid/factories.h"
#include "../reid/person_pixels.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::reid::detail {

namespace {

using PointT = pcl::PointXYZRGB;
using Cloud = pcl::PointCloud<PointT>;
using Normals = pcl::PointCloud<pcl::Normal>;

/// Voxel size of the person's cloud, m (voxel centroids; grid anchored at the root joint so that
/// the cloud does not depend on where the person stands). At VGA and 2.5 m the depth pixels are
/// 4.8 mm apart: about 3 x 3 pixels per voxel, about 140 points within R = 0.1 m of a surface point.
/// Measured (extraction_timing_test, one core): 0.01 m makes PFH 3x and FPFH 3x slower (PFH cost grows
/// with the square of the neighbours), 0.02 m 3x faster; 0.015 m keeps every method >= 10x faster than
/// the thesis's Table 4.1.
constexpr float kVoxel = 0.015f;
/// Radius of the normal estimation, m.
constexpr float kNormalRadius = 0.05f;
/// A joint is moved to the nearest point of the person's cloud (joints lie inside the body) when
/// that point is within this many descriptor radii; else it has no descriptor.
constexpr float kSnapRadii = 2.0f;
/// Fewest cloud points within the descriptor radius of a keypoint.
constexpr int kMinNeighbours = 10;
/// Normals are oriented towards a viewpoint this far in front of the root joint (along -z), m.
constexpr float kViewDistance = 10.0f;

enum class Kind { Pfh, PfhRgb, Fpfh, Shot, ShotRgb };

int dimsOf(Kind k) {
  switch (k) {
    case Kind::Pfh: return 125;
    case Kind::PfhRgb: return 250;
    case Kind::Fpfh: return 33;
    case Kind::Shot: return 352;
    case Kind::ShotRgb: return 1344;
  }
  return 0;
}
bool needsColour(Kind k) { return k == Kind::PfhRgb || k == Kind::ShotRgb; }

/// The masked depth pixels back-projected (Frame::pointAt: organized cloud or depth + depth
/// intrinsics), coloured from the registered colour image (pixel coordinates scaled when the
/// resolutions differ), voxel-averaged on a grid anchored at `anchor`.
Cloud::Ptr personCloud(const PersonView& view, const Eigen::Vector3f& anchor) {
  struct Acc { double x = 0, y = 0, z = 0, r = 0, g = 0, b = 0; int n = 0; };
  std::unordered_map<std::uint64_t, Acc> voxels;
  std::vector<std::uint64_t> order;  // first-seen order: deterministic output
  const cv::Mat& m = view.mask;
  const cv::Mat& c = view.frame.color;
  const float inv = 1.0f / kVoxel;
  voxels.reserve(std::size_t(cv::countNonZero(m) / 4 + 16));
  person_px::forEachPersonPoint(view, [&](int u, int v, const Eigen::Vector3f& p) {
    const Eigen::Vector3f q = (p - anchor) * inv;
    const auto ix = std::int64_t(std::floor(q.x())), iy = std::int64_t(std::floor(q.y())),
               iz = std::int64_t(std::floor(q.z()));
    if (std::abs(ix) > 1000000 || std::abs(iy) > 1000000 || std::abs(iz) > 1000000) return;
    const std::uint64_t key = (std::uint64_t(ix + (1 << 20)) << 42) | (std::uint64_t(iy + (1 << 20)) << 21) |
                              std::uint64_t(iz + (1 << 20));
    auto [it, fresh] = voxels.try_emplace(key);
    if (fresh) order.push_back(key);
    Acc& a = it->second;
    a.x += p.x(), a.y += p.y(), a.z += p.z(), ++a.n;
    if (!c.empty()) {
      const cv::Vec3b bgr = c.at<cv::Vec3b>(person_px::mapPixel({float(u), float(v)}, m.cols, m.rows, c.cols, c.rows));
      a.b += bgr[0], a.g += bgr[1], a.r += bgr[2];
    }
  });
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(order.size());
  for (std::uint64_t key : order) {
    const Acc& a = voxels[key];
    PointT pt;
    pt.x = float(a.x / a.n), pt.y = float(a.y / a.n), pt.z = float(a.z / a.n);
    pt.r = std::uint8_t(std::lround(a.r / a.n)), pt.g = std::uint8_t(std::lround(a.g / a.n)),
    pt.b = std::uint8_t(std::lround(a.b / a.n));
    cloud->push_back(pt);
  }
  cloud->width = std::uint32_t(cloud->size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

template <class Sig>
const float* histogramOf(const Sig& s) { return s.histogram; }
inline const float* histogramOf(const pcl::SHOT352& s) { return s.descriptor; }
inline const float* histogramOf(const pcl::SHOT1344& s) { return s.descriptor; }

/// Runs one PCL estimator at the keypoints on the person's cloud; copies finite, non-zero rows.
template <class Est, class Sig>
void describe(const Cloud::Ptr& cloud, const Normals::Ptr& normals, const Cloud::Ptr& keypoints,
              const pcl::search::KdTree<PointT>::Ptr& tree, double radius, const std::vector<int>& rows_of,
              Signature& sig) {
  Est est;
  est.setInputCloud(keypoints);
  est.setSearchSurface(cloud);
  est.setInputNormals(normals);
  est.setSearchMethod(tree);
  est.setRadiusSearch(radius);
  pcl::PointCloud<Sig> out;
  est.compute(out);
  const int d = sig.rows.cols;
  for (std::size_t k = 0; k < out.size() && k < rows_of.size(); ++k) {
    const float* h = histogramOf(out[k]);
    bool ok = false;
    for (int j = 0; j < d; ++j) {
      if (!std::isfinite(h[j])) { ok = false; break; }
      if (h[j] != 0.0f) ok = true;
    }
    if (!ok) continue;
    std::copy(h, h + d, sig.rows.ptr<float>(rows_of[k]));
    sig.valid[std::size_t(rows_of[k])] = 1;
  }
}

class Descriptor3d final : public Extractor {
 public:
  Descriptor3d(const ReidOptions& o, Kind kind) : options_(o), kind_(kind), name_(o.method) {}
  const std::string& name() const override { return name_; }
  Metric metric() const override { return Metric::L2; }
  bool perJoint() const override { return true; }
  int dims() const override { return dimsOf(kind_); }

  Signature compute(const PersonView& view) const override {
    person_px::checkDepthView(view, name_);
    if (needsColour(kind_)) person_px::checkColourView(view, name_);
    else if (!view.frame.color.empty() && view.frame.color.type() != CV_8UC3)
      throw Error(view.frame.source.empty() ? "reid" : view.frame.source, "reid method " + name_ + ": colour image is not CV_8UC3");
    Signature sig = person_px::emptySignature(view, name_, Metric::L2, true);
    const Skeleton& sk = view.skeleton;
    sig.rows = cv::Mat::zeros(int(sk.size()), dims(), CV_32F);
    sig.valid.assign(sk.size(), 0);

    const Eigen::Vector3d root = sk[std::size_t(rootJoint(sk.jointSet()))].position;
    const Eigen::Vector3f anchor = root.allFinite() ? Eigen::Vector3f(root.cast<float>()) : Eigen::Vector3f::Zero();
    Cloud::Ptr cloud = personCloud(view, anchor);
    if (cloud->size() < std::size_t(kMinNeighbours)) return sig;
    pcl::search::KdTree<PointT>::Ptr tree(new pcl::search::KdTree<PointT>(false));  // unsorted: faster
    tree->setInputCloud(cloud);

    // Keypoints: the joints moved to the nearest point of the cloud.
    const float radius = float(options_.radius_3d_m);
    Cloud::Ptr keypoints(new Cloud);
    std::vector<int> rows_of;
    std::vector<int> idx;
    std::vector<float> d2;
    for (int i : signatureJoints(sk.jointSet(), options_.no_hands_feet)) {
      const Eigen::Vector3d& p = sk[std::size_t(i)].position;
      if (!p.allFinite() || !(p.z() > 0)) continue;
      PointT q;
      q.x = float(p.x()), q.y = float(p.y()), q.z = float(p.z());
      if (tree->nearestKSearch(q, 1, idx, d2) < 1 || d2[0] > kSnapRadii * kSnapRadii * radius * radius) continue;
      const PointT& snapped = (*cloud)[std::size_t(idx[0])];
      if (tree->radiusSearch(snapped, radius, idx, d2) < kMinNeighbours) continue;
      keypoints->push_back(snapped);
      rows_of.push_back(i);
    }
    if (keypoints->empty()) return sig;
    keypoints->width = std::uint32_t(keypoints->size());
    keypoints->height = 1;

    // Only the points within R of a keypoint (2 R for FPFH, whose SPFHs at the neighbours need their
    // own neighbours) enter the descriptors: normals and features on that part, normals estimated on
    // the whole cloud's neighbourhoods. The descriptors equal those computed on the whole cloud.
    const float reach = kind_ == Kind::Fpfh ? 2 * radius : radius;
    std::vector<std::uint8_t> needed(cloud->size(), 0);
    for (const PointT& k : keypoints->points) {
      tree->radiusSearch(k, reach, idx, d2);
      for (int j : idx) needed[std::size_t(j)] = 1;
    }
    Cloud::Ptr part(new Cloud);
    for (std::size_t j = 0; j < cloud->size(); ++j)
      if (needed[j]) part->push_back((*cloud)[j]);
    part->width = std::uint32_t(part->size());
    part->height = 1;
    part->is_dense = true;

    Normals::Ptr normals(new Normals);
    pcl::NormalEstimation<PointT, pcl::Normal> ne;
    ne.setInputCloud(part);
    ne.setSearchSurface(cloud);
    ne.setSearchMethod(tree);
    ne.setRadiusSearch(kNormalRadius);
    ne.setViewPoint(anchor.x(), anchor.y(), anchor.z() - kViewDistance);
    ne.compute(*normals);
    pcl::search::KdTree<PointT>::Ptr part_tree(new pcl::search::KdTree<PointT>(false));
    part_tree->setInputCloud(part);

    switch (kind_) {
      case Kind::Pfh:
        describe<pcl::PFHEstimation<PointT, pcl::Normal, pcl::PFHSignature125>, pcl::PFHSignature125>(part, normals, keypoints, part_tree, radius, rows_of, sig);
        break;
      case Kind::PfhRgb:
        describe<pcl::PFHRGBEstimation<PointT, pcl::Normal, pcl::PFHRGBSignature250>, pcl::PFHRGBSignature250>(part, normals, keypoints, part_tree, radius, rows_of, sig);
        break;
      case Kind::Fpfh:
        describe<pcl::FPFHEstimation<PointT, pcl::Normal, pcl::FPFHSignature33>, pcl::FPFHSignature33>(part, normals, keypoints, part_tree, radius, rows_of, sig);
        break;
      case Kind::Shot:
        describe<pcl::SHOTEstimation<PointT, pcl::Normal, pcl::SHOT352>, pcl::SHOT352>(part, normals, keypoints, part_tree, radius, rows_of, sig);
        break;
      case Kind::ShotRgb:
        describe<pcl::SHOTColorEstimation<PointT, pcl::Normal, pcl::SHOT1344>, pcl::SHOT1344>(part, normals, keypoints, part_tree, radius, rows_of, sig);
        break;
    }
    return sig;
  }

 private:
  ReidOptions options_;
  Kind kind_;
  std::string name_;
};

}  // namespace

std::unique_ptr<Extractor> make3dExtractor(const ReidOptions& options) {
  const std::string& m = options.method;
  Kind kind;
  if (m == "pfh") kind = Kind::Pfh;
  else if (m == "pfhrgb") kind = Kind::PfhRgb;
  else if (m == "fpfh") kind = Kind::Fpfh;
  else if (m == "shot") kind = Kind::Shot;
  else if (m == "shotrgb") kind = Kind::ShotRgb;
  else return nullptr;
  return std::make_unique<Descriptor3d>(options, kind);
}

}  // namespace rgbd_people::reid::detail
