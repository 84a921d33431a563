// Long-term re-identification, the face baseline (thesis 4.2.7 and A.1, Fig. A.3): Viola-Jones face
// detection in a window around the skeleton's head joint and the descriptor at facial points
// (docs/reid-longterm.md, "Faces").
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/longterm_options.h"
#include "rgbd_people/reid/longterm.h"

namespace rgbd_people {

void FaceOptions::validate() const {
  auto check = [](bool ok, const std::string& key, const std::string& problem) {
    if (!ok) throw Error("reid_face", key + ": " + problem);
  };
  check(!cascade.empty(), "cascade", "must name a cascade file");
  check(std::isfinite(head_width_m) && head_width_m >= 0.05 && head_width_m <= 0.5, "head_width_m", "must be in [0.05, 0.5] m");
  check(std::isfinite(search_head_widths) && search_head_widths >= 1 && search_head_widths <= 20, "search_head_widths",
        "must be in [1, 20]");
  check(std::isfinite(scaled_head_px) && scaled_head_px >= 24 && scaled_head_px <= 1000, "scaled_head_px",
        "must be in [24, 1000] px");
  check(std::isfinite(scale_factor) && scale_factor > 1.001 && scale_factor <= 2, "scale_factor", "must be in (1.001, 2]");
  check(min_neighbors >= 0 && min_neighbors <= 100, "min_neighbors", "must be in [0, 100]");
  check(min_face_px >= 1 && min_face_px <= 1000, "min_face_px", "must be in [1, 1000] px");
  check(std::isfinite(max_offset_head_widths) && max_offset_head_widths > 0, "max_offset_head_widths", "must be > 0");
}

namespace reid {

struct FaceFinder::Impl {
  FaceOptions options;
  cv::CascadeClassifier cascade;
};

FaceFinder::FaceFinder(const FaceOptions& options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = options;
  if (!std::filesystem::is_regular_file(options.cascade))
    throw Error(options.cascade, "no such face cascade (Debian: apt-get install opencv-data; or set reid_face.cascade)");
  bool loaded = false;
  try {
    loaded = impl_->cascade.load(options.cascade);
  } catch (const cv::Exception&) {
    loaded = false;
  }
  if (!loaded || impl_->cascade.empty()) throw Error(options.cascade, "not an OpenCV cascade classifier file");
}

FaceFinder::~FaceFinder() = default;
FaceFinder::FaceFinder(FaceFinder&&) noexcept = default;
FaceFinder& FaceFinder::operator=(FaceFinder&&) noexcept = default;

cv::Rect FaceFinder::window(const Eigen::Vector3d& head, const Intrinsics& K, cv::Size image) const {
  if (!head.allFinite() || head.z() <= 0.05) return {};
  const Eigen::Vector2d c = K.project(head);
  const double side = impl_->options.search_head_widths * K.fx * impl_->options.head_width_m / head.z();
  const cv::Rect w(int(std::lround(c.x() - 0.5 * side)), int(std::lround(c.y() - 0.5 * side)), int(std::lround(side)),
                   int(std::lround(side)));
  return w & cv::Rect(0, 0, image.width, image.height);
}

cv::Rect FaceFinder::find(const cv::Mat& bgr, const Intrinsics& K, const Eigen::Vector3d& head) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("reid::FaceFinder", "the colour image must be CV_8UC3 (BGR)");
  const FaceOptions& o = impl_->options;
  const cv::Rect w = window(head, K, bgr.size());
  if (w.width < 8 || w.height < 8) return {};
  const double head_px = K.fx * o.head_width_m / head.z();
  const double scale = o.scaled_head_px / head_px;
  cv::Mat scaled, gray;
  cv::resize(bgr(w), scaled, {}, scale, scale, scale > 1 ? cv::INTER_LINEAR : cv::INTER_AREA);
  // No histogram equalisation: on dark backgrounds it turns hair and plain skin into faces
  // (docs/reid-longterm.md, "Faces").
  cv::cvtColor(scaled, gray, cv::COLOR_BGR2GRAY);
  std::vector<cv::Rect> faces;
  impl_->cascade.detectMultiScale(gray, faces, o.scale_factor, o.min_neighbors, 0, cv::Size(o.min_face_px, o.min_face_px));
  const Eigen::Vector2d c = K.project(head);
  cv::Rect best;
  double best_d = o.max_offset_head_widths * head_px;
  for (const cv::Rect& f : faces) {
    const double x = w.x + (f.x + 0.5 * f.width) / scale, y = w.y + (f.y + 0.5 * f.height) / scale;
    const double d = std::hypot(x - c.x(), y - c.y());
    if (d > best_d) continue;
    best_d = d;
    best = cv::Rect(int(std::lround(w.x + f.x / scale)), int(std::lround(w.y + f.y / scale)), int(std::lround(f.width / scale)),
                    int(std::lround(f.height / scale)));
  }
  return best & cv::Rect(0, 0, bgr.cols, bgr.rows);
}

std::vector<double> faceDescriptor(const cv::Mat& bgr, const cv::Rect& face) {
  const char* source = "reid::faceDescriptor";
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error(source, "the colour image must be CV_8UC3 (BGR)");
  if (face.width < 8 || face.height < 8 || (face & cv::Rect(0, 0, bgr.cols, bgr.rows)) != face)
    throw Error(source, "the face box must lie inside the image and be at least 8 x 8 pixels");
  constexpr int kSide = 64;
  cv::Mat resized, grey;
  cv::resize(bgr(face), resized, cv::Size(kSide, kSide), 0, 0, cv::INTER_AREA);
  cv::cvtColor(resized, grey, cv::COLOR_BGR2GRAY);
  // The fiducials as fractions of the box (x, y): eye corners, nostrils, mouth corners, lips.
  static const double kFiducials[10][2] = {{0.22, 0.40}, {0.40, 0.40}, {0.60, 0.40}, {0.78, 0.40}, {0.42, 0.62},
                                           {0.58, 0.62}, {0.35, 0.76}, {0.65, 0.76}, {0.50, 0.72}, {0.50, 0.82}};
  static const cv::HOGDescriptor hog(cv::Size(16, 16), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
  std::vector<cv::Point> at;
  for (const auto& f : kFiducials) at.emplace_back(int(f[0] * kSide) - 8, int(f[1] * kSide) - 8);
  std::vector<float> h;
  hog.compute(grey, h, cv::Size(), cv::Size(), at);
  std::vector<double> out(h.begin(), h.end());
  const cv::Scalar cheek = cv::mean(resized(cv::Rect(12, 40, 10, 10))), eye = cv::mean(resized(cv::Rect(14, 22, 12, 6)));
  for (int c = 0; c < 3; ++c) out.push_back(cheek[c] / 255.0);
  for (int c = 0; c < 3; ++c) out.push_back(eye[c] / 255.0);
  if (out.size() != kFaceDescriptorSize) throw Error(source, "HOG gave " + std::to_string(h.size()) + " values");
  return out;
}

}  // namespace reid
}  // namespace rgbd_people
