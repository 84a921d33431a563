// The PCL baseline: pcl::people::GroundBasedPeopleDetectionApp<pcl::PointXYZRGBA> on a Frame.
// The only file of the project that instantiates PCL's people templates (docs/baseline-pcl.md).
#include "rgbd_people/baseline/pcl_people.h"

#include <pcl/people/ground_based_people_detection_app.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/ground_plane.h"

namespace rgbd_people::baseline {

namespace {

using PointT = pcl::PointXYZRGBA;
using Clock = std::chrono::steady_clock;

// Length of pcl::people::HOG's descriptor with its defaults (64x128 window, 8-pixel bins, 9
// orientations, 4 normalisations per cell over the 14x6 inner cells): PersonClassifier::evaluate
// allocates the descriptor with one float per SVM weight and HOG::compute writes this many, so a file
// with fewer weights would overflow PCL's buffer.
constexpr std::size_t kPclHogLength = 14 * 6 * 9 * 4;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void requireOption(bool ok, const std::string& key, const std::string& problem) {
  if (!ok) throw Error("pcl baseline", key + ": " + problem);
}

bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

void PclPeopleOptions::validate() const {
  requireOption(finitePositive(voxel_size) && voxel_size <= 1.0, "voxel_size",
                "must be in (0, 1] m, got " + std::to_string(voxel_size));
  requireOption(finitePositive(min_height), "min_height", "must be a positive number");
  requireOption(std::isfinite(max_height) && max_height > min_height, "max_height", "must be larger than min_height");
  requireOption(finitePositive(min_width), "min_width", "must be a positive number");
  requireOption(std::isfinite(max_width) && max_width > min_width, "max_width", "must be larger than min_width");
  requireOption(finitePositive(heads_min_distance), "heads_min_distance", "must be a positive number");
  requireOption(std::isfinite(min_confidence), "min_confidence", "must be a finite number");
  requireOption(sampling_factor >= 1 && sampling_factor <= 16, "sampling_factor", "must be in 1..16");
  requireOption(!svm_file.empty(), "svm_file", "PCL's detector needs its linear SVM file (PCL format)");
  // PCL sizes clusters as height * width / voxel^2 points, in int.
  requireOption(max_height * max_width / (voxel_size * voxel_size) < 1e9, "max_width",
                "max_height * max_width / voxel_size^2 overflows PCL's point limit");
}

PclPeopleOptions fromDetectorOptions(const DetectorOptions& options) {
  if (options.svm_file.empty())
    throw Error("detector.svm_file", "the PCL baseline needs a linear SVM file in PCL's format (PCL has no other classifier)");
  PclPeopleOptions o;
  o.voxel_size = options.voxel_size;
  o.min_height = options.min_height;
  o.max_height = options.max_height;
  o.min_width = options.min_width;
  o.max_width = options.max_width;
  o.heads_min_distance = options.heads_min_distance;
  o.min_confidence = options.min_confidence_pcl;
  o.svm_file = options.svm_file;
  return o;
}

struct PclPeopleDetector::Impl {
  PclPeopleOptions options;
  pcl::people::GroundBasedPeopleDetectionApp<PointT> app;
  pcl::PointCloud<PointT>::Ptr cloud{new pcl::PointCloud<PointT>};
  std::vector<pcl::people::PersonCluster<PointT>> clusters;
  std::vector<Detection> candidates;
  double compute_ms = 0.0;
  double convert_ms = 0.0;
  PclPeopleStats stats;

  /// Fills `cloud`; returns the number of valid points.
  std::size_t toCloud(const Frame& frame);
};

PclPeopleDetector::PclPeopleDetector(const PclPeopleOptions& options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = options;
  const std::string& svm = options.svm_file;
  if (!std::ifstream(svm).good()) throw Error(svm, "cannot open the SVM file");
  pcl::people::PersonClassifier<pcl::RGB> classifier;
  if (!classifier.loadSVMFromFile(svm)) throw Error(svm, "not a linear SVM in PCL's format (no weights)");
  int window_height = 0, window_width = 0;
  std::vector<float> weights;
  float offset = 0.0f;
  classifier.getSVM(window_height, window_width, weights, offset);
  if (window_height != 128 || window_width != 64)
    throw Error(svm, "window is " + std::to_string(window_width) + "x" + std::to_string(window_height) +
                         ", PCL's HOG works on 64x128 only");
  if (weights.size() != kPclHogLength)
    throw Error(svm, "holds " + std::to_string(weights.size()) + " weights, PCL's HOG has " +
                         std::to_string(kPclHogLength) + " features");
  for (float w : weights)
    if (!std::isfinite(w)) throw Error(svm, "a weight is not a finite number");
  if (!std::isfinite(offset)) throw Error(svm, "the offset b is not a finite number");

  auto& app = impl_->app;
  app.setClassifier(classifier);
  app.setVoxelSize(static_cast<float>(options.voxel_size));
  app.setPersonClusterLimits(static_cast<float>(options.min_height), static_cast<float>(options.max_height),
                             static_cast<float>(options.min_width), static_cast<float>(options.max_width));
  app.setMinimumDistanceBetweenHeads(static_cast<float>(options.heads_min_distance));
  app.setSamplingFactor(options.sampling_factor);
  app.setSensorPortraitOrientation(false);
  app.setHeadCentroid(true);
}

PclPeopleDetector::~PclPeopleDetector() = default;

// Organized cloud, row-major like PCL's grabber: point (u, v) at index v * width + u, colour from
// the BGR image, alpha 255; a missing point is NaN in x, y and z (its colour kept, as PCL's grabber
// does, since the HOG reads the colour of every pixel).
std::size_t PclPeopleDetector::Impl::toCloud(const Frame& frame) {
  const cv::Mat& color = frame.color;
  const int width = color.cols, height = color.rows;
  pcl::PointCloud<PointT>& c = *cloud;
  c.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  c.width = static_cast<std::uint32_t>(width);
  c.height = static_cast<std::uint32_t>(height);
  c.is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const bool use_points = frame.hasPoints();
  const Intrinsics& k = frame.depth_intrinsics;
  const float ifx = static_cast<float>(1.0 / k.fx), ify = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  std::size_t valid = 0;
  for (int v = 0; v < height; ++v) {
    const cv::Vec3b* bgr = color.ptr<cv::Vec3b>(v);
    const cv::Vec3f* pts = use_points ? frame.points.ptr<cv::Vec3f>(v) : nullptr;
    const float* z = use_points ? nullptr : frame.depth.ptr<float>(v);
    PointT* out = &c[static_cast<std::size_t>(v) * static_cast<std::size_t>(width)];
    for (int u = 0; u < width; ++u) {
      PointT& p = out[u];
      float x, y, d;
      if (use_points) {
        x = pts[u][0], y = pts[u][1], d = pts[u][2];
      } else {
        d = z[u];
        x = (static_cast<float>(u) - cx) * d * ifx;
        y = (static_cast<float>(v) - cy) * d * ify;
      }
      if (std::isfinite(x) && std::isfinite(y) && std::isfinite(d) && d > 0.0f) {
        p.x = x, p.y = y, p.z = d;
        ++valid;
      } else {
        p.x = p.y = p.z = nan;
      }
      p.data[3] = 1.0f;
      p.b = bgr[u][0], p.g = bgr[u][1], p.r = bgr[u][2], p.a = 255;
    }
  }
  return valid;
}

DetectionFrame PclPeopleDetector::detect(const Frame& frame, const Eigen::Vector4d& g) {
  const std::string source = frame.source.empty() ? std::string("frame") : frame.source;
  Impl& im = *impl_;
  im.candidates.clear();
  im.clusters.clear();
  im.compute_ms = im.convert_ms = 0.0;
  im.stats = PclPeopleStats();

  // ---- checks: PCL itself checks nothing of this and would read out of bounds or divide by 0.
  require(frame.hasColor(), source, "the PCL baseline needs a colour image (PCL's detector has no depth-only mode)");
  require(frame.color.type() == CV_8UC3, source, "colour image is not 8-bit BGR");
  require(frame.hasPoints() || frame.hasDepth(), source, "the frame has neither depth nor points");
  const cv::Mat& geometry = frame.hasPoints() ? frame.points : frame.depth;
  require(geometry.type() == (frame.hasPoints() ? CV_32FC3 : CV_32FC1), source,
          frame.hasPoints() ? "points are not CV_32FC3" : "depth is not CV_32FC1");
  require(geometry.size() == frame.color.size(), source,
          "the PCL baseline needs colour and depth of the same size (colour " + std::to_string(frame.color.cols) + "x" +
              std::to_string(frame.color.rows) + ", depth " + std::to_string(geometry.cols) + "x" +
              std::to_string(geometry.rows) + "); use sampling_factor for a lower depth resolution");
  if (!frame.hasPoints()) frame.depth_intrinsics.validate(source + " (depth intrinsics)");
  const Intrinsics& k = frame.color_intrinsics.valid() ? frame.color_intrinsics : frame.depth_intrinsics;
  k.validate(source + " (colour intrinsics)");
  const GroundPlane plane(g[0], g[1], g[2], g[3], source + " (ground plane)");  // finite, non-zero normal, d != 0

  DetectionFrame out;
  out.frame = frame.index;
  out.stamp = frame.stamp;

  // ---- conversion
  const Clock::time_point t0 = Clock::now();
  const std::size_t valid = im.toCloud(frame);
  im.convert_ms = msSince(t0);
  im.stats.input_points = valid;
  // No valid point: nothing to detect, and PCL's plane model and k-d tree are not asked to cope.
  if (valid == 0) return out;

  // ---- PCL
  // PCL's plane inlier test takes |a x + b y + c z + d| as the distance: the normal must be unit.
  // The sign is left as given (PCL's convention).
  Eigen::VectorXf ground = (g / g.head<3>().norm()).cast<float>();
  Eigen::Matrix3f intrinsics;
  intrinsics << static_cast<float>(k.fx), 0.0f, static_cast<float>(k.cx), 0.0f, static_cast<float>(k.fy),
      static_cast<float>(k.cy), 0.0f, 0.0f, 1.0f;
  im.app.setInputCloud(im.cloud);
  im.app.setGround(ground);
  im.app.setIntrinsics(intrinsics);
  const Clock::time_point t1 = Clock::now();
  const bool ok = im.app.compute(im.clusters);
  im.compute_ms = msSince(t1);
  if (!ok) throw Error(source, "PCL's GroundBasedPeopleDetectionApp::compute failed");
  if (const auto filtered = im.app.getFilteredCloud()) im.stats.voxels = filtered->size();
  if (const auto no_ground = im.app.getNoGroundCloud()) im.stats.non_ground_voxels = no_ground->size();
  im.stats.candidates = im.clusters.size();

  // ---- PersonCluster -> Detection
  // world_xyz: the frame's world when it has a sensor pose, else the ground-plane frame; NaN when
  // neither exists (a camera looking straight down has no ground-plane x axis).
  std::optional<Pose> to_world = frame.sensor_pose;
  if (!to_world && !im.clusters.empty()) {
    try {
      to_world = plane.groundFromCamera();
    } catch (const Error&) {
    }
  }
  for (auto& c : im.clusters) {
    Detection d;
    const Eigen::Vector3d centre = c.getTCenter().cast<double>();
    const Eigen::Vector3d top = c.getTTop().cast<double>();
    const Eigen::Vector3d bottom = c.getTBottom().cast<double>();
    d.camera_xyz = centre;
    d.world_xyz = to_world ? Eigen::Vector3d(*to_world * centre) : Eigen::Vector3d::Constant(std::nan(""));
    d.height = c.getHeight();
    d.confidence = c.getPersonConfidence();  // NaN when PCL could not score the box
    d.has_image_confidence = true;
    // The box PCL scores (PersonClassifier::evaluate before its 1/0.75 enlargement): height from the
    // projected top to the projected bottom, half as wide, centred on the projected centre.
    if (centre.z() > 0 && top.z() > 0 && bottom.z() > 0) {
      const Eigen::Vector2d pc = k.project(centre), pt = k.project(top), pb = k.project(bottom);
      const double h = pb.y() - pt.y(), w = h / 2.0;
      d.box = cv::Rect2d(pc.x() - w / 2.0, pc.y() - h / 2.0, w, h);
      d.occluded = !(k.contains(d.box.x, d.box.y) && k.contains(d.box.x + d.box.width, d.box.y + d.box.height));
    } else {
      d.box = cv::Rect2d(0, 0, 0, 0);
      d.occluded = true;
    }
    d.sensor_id = "";
    im.candidates.push_back(d);
    if (d.confidence > im.options.min_confidence) out.detections.push_back(d);
  }
  return out;
}

const std::vector<Detection>& PclPeopleDetector::lastCandidates() const { return impl_->candidates; }
double PclPeopleDetector::lastMilliseconds() const { return impl_->compute_ms; }
double PclPeopleDetector::lastConversionMilliseconds() const { return impl_->convert_ms; }
const PclPeopleStats& PclPeopleDetector::lastStats() const { return impl_->stats; }
const PclPeopleOptions& PclPeopleDetector::options() const { return impl_->options; }

}  // namespace rgbd_people::baseline
