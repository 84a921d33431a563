// The 2D descriptors of the Skeleton-based Person Signature (thesis 4.1.4): SIFT, ORB, BRISK and
// AKAZE from OpenCV's features2d, BRIEF and FREAK of the project's own (brief.h, freak.h), computed
// at the skeleton joints projected into the colour image, with the eq. 4.1 radius r = f R / z.
// docs/reid-descriptors.md explains how r sets each method's patch, orientation and validity.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "box_sampler.h"
#include "brief.h"
#include "factories.h"
#include "freak.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::reid::detail {
namespace {

enum class Kind { Sift, OpponentSift, Orb, Brisk, Akaze, Brief, Freak };
// SIFT on the intensity and on the two opponent-colour channels (van de Sande et al. 2010,
// "OpponentSIFT"): grey SIFT cannot tell plain clothes of similar intensity apart.
bool siftLike(Kind k) { return k == Kind::Sift || k == Kind::OpponentSift; }

// A joint is described only when its pixel lies on the person's mask dilated by this many pixels
// (at 640 mask columns; scaled with the mask's width, at least 1): joints a little off the
// silhouette (thin limbs, skeleton noise) still count, joints on the background do not.
constexpr double kMaskSlackAt640 = 3.0;
// Smallest usable radius, px: below it no pattern has more than a few distinct pixels.
constexpr double kMinRadiusPx = 2.0;
// The grey crop around the joints: each joint's disc widened to what the method reads (see
// cropReach), the origin put on a multiple of 16 so that the 2:1 pyramid subsampling of SIFT
// sees the same pixel grid as on the whole image.
constexpr int kCropAlign = 16;

// SIFT: its 4 x 4 grid of cells spans 3 KeyPoint::size on each side of the keypoint (cell width =
// 3 size / 2, OpenCV's SIFT_DESCR_SCL_FCTR * size / 2), so size = r / 3 puts the grid on the
// square circumscribing the disc of radius r. The octave and layer are those the SIFT detector
// gives a keypoint of that size (size = 2 x 1.6 x 2^(octave + layer / 3)), so that the smoothing
// grows with r as in scale space.
// OpenCV 4.6's SIFT corrupts its heap for tiny keypoints (size 0.8 did, in test ExtremeRadii):
// sizes stay >= 2 (the detector's smallest, octave -1), i.e. r < 6 px is described at 6 px.
constexpr double kSiftSizePerRadius = 1.0 / 3.0;
constexpr double kSiftMinSize = 2.0;
constexpr double kSiftBaseSize = 3.2;
// ORB: the 31 x 31 patch (half-side 15.5 px) at pyramid level 0 (ORB ignores KeyPoint::size).
constexpr double kOrbHalfPatch = 15.5;
// BRISK: its sampling pattern (outer ring and its smoothing) reaches 1.6 KeyPoint::size (measured
// on OpenCV 4.6 by perturbing the image outside a growing disc), so size = r / 1.6; BRISK's
// smallest scale reaches 12 px, so smaller r are described at 12 px.
constexpr double kBriskReachPerSize = 1.6;
// AKAZE (MLDB, 486 bits): the 3 grids span 10 sampling steps on each side of the keypoint; at
// level 0 with step 2 (the AKAZE detector's level-0 keypoint: size 3 x 1.6, step round(size / 2))
// that is 20 px.
constexpr double kAkazeHalfWidthSteps = 10.0;
constexpr double kAkazeNativeHalfWidth = 20.0;

struct Candidate {
  int joint = -1;
  cv::Point2f pixel;  ///< in the crop
  double radius = 0.0;
};

const char* kindName(Kind k) {
  switch (k) {
    case Kind::Sift: return "sift";
    case Kind::OpponentSift: return "opponent-sift";
    case Kind::Orb: return "orb";
    case Kind::Brisk: return "brisk";
    case Kind::Akaze: return "akaze";
    case Kind::Brief: return "brief";
    case Kind::Freak: return "freak";
  }
  return "?";
}

int kindDims(Kind k) {
  switch (k) {
    case Kind::Sift: return 128;
    case Kind::OpponentSift: return 3 * 128;
    case Kind::Orb: return 32;
    case Kind::Brisk: return 64;
    case Kind::Akaze: return 61;
    case Kind::Brief: return Brief::kBytes;
    case Kind::Freak: return Freak::kBytes;
  }
  return 0;
}

// How far from a joint (px) the method reads pixels, with its smoothing, for radius r.
double cropReach(Kind k, double r) {
  switch (k) {
    case Kind::Sift:
    case Kind::OpponentSift: return 2.5 * r + 16.0;                 // window radius 1.77 r, level blur 3 x r / 6
    // ORB and AKAZE are resampled to their native radius (describeResampled): at that scale ORB
    // needs 31 px to the edge besides the 15.5 px patch (40 px = 2.6 x 15.5), AKAZE its grid corner
    // (28 px) and some room for the diffusion (48 px = 2.4 x 20).
    case Kind::Orb: return 2.6 * r;
    case Kind::Akaze: return 2.4 * r;
    case Kind::Brisk: return 1.2 * r + 16.0;  // smallest pattern reaches 12 px
    case Kind::Brief: return Brief::kReach * r + 2.0;
    case Kind::Freak: return Freak::kReach * r + 2.0;
  }
  return 2.5 * r + 16.0;
}

bool onMask(const cv::Mat& mask, cv::Size colour, cv::Point2f p) {
  const double sx = double(mask.cols) / colour.width, sy = double(mask.rows) / colour.height;
  const int u = cvRound((p.x + 0.5) * sx - 0.5), v = cvRound((p.y + 0.5) * sy - 0.5);
  const int d = std::max(1, int(std::lround(kMaskSlackAt640 * mask.cols / 640.0)));
  const cv::Rect window = cv::Rect(u - d, v - d, 2 * d + 1, 2 * d + 1) & cv::Rect(0, 0, mask.cols, mask.rows);
  return window.area() > 0 && cv::countNonZero(mask(window)) > 0;
}

class Descriptor2d final : public Extractor {
 public:
  Descriptor2d(Kind kind, ReidOptions options) : kind_(kind), name_(kindName(kind)), options_(std::move(options)) {
  }

  const std::string& name() const override { return name_; }
  Metric metric() const override { return siftLike(kind_) ? Metric::L2 : Metric::Hamming; }
  bool perJoint() const override { return true; }
  int dims() const override { return kindDims(kind_); }

  Signature compute(const PersonView& view) const override {
    checkView(view);
    const std::vector<JointKeypoint> keypoints = jointKeypoints(view, options_);
    const Skeleton& sk = view.skeleton;
    const int n = int(sk.size());

    Signature s;
    s.method = name_;
    s.metric = metric();
    s.per_joint = true;
    s.set = sk.jointSet();
    s.rows = cv::Mat::zeros(n, dims(), siftLike(kind_) ? CV_32F : CV_8U);
    s.valid.assign(std::size_t(n), 0);
    for (std::size_t i = 0; i < sk.size(); ++i) s.state.push_back(sk[i].state);
    s.person = view.person;
    s.sequence = view.sequence;
    s.frame = view.frame.index;
    s.stamp = view.frame.stamp;

    const cv::Mat& colour = view.frame.color;
    std::vector<Candidate> candidates;
    cv::Rect2d box;
    for (int j : signatureJoints(s.set, options_.no_hands_feet)) {
      const JointKeypoint& kp = keypoints[std::size_t(j)];
      if (!kp.valid || !(kp.radius_px >= kMinRadiusPx) || !std::isfinite(kp.radius_px)) continue;
      if (!discInside(kp.pixel, kp.radius_px, colour.cols, colour.rows)) continue;
      if (!onMask(view.mask, colour.size(), kp.pixel)) continue;
      candidates.push_back({j, kp.pixel, double(kp.radius_px)});
      const double m = cropReach(kind_, kp.radius_px);
      const cv::Rect2d b(kp.pixel.x - m, kp.pixel.y - m, 2 * m, 2 * m);
      box = candidates.size() == 1 ? b : (box | b);
    }
    if (candidates.empty()) return s;

    const int x0 = std::max(0, int(std::floor(box.x)) / kCropAlign * kCropAlign);
    const int y0 = std::max(0, int(std::floor(box.y)) / kCropAlign * kCropAlign);
    const int x1 = std::min(colour.cols, int(std::ceil(box.x + box.width)));
    const int y1 = std::min(colour.rows, int(std::ceil(box.y + box.height)));
    const cv::Rect crop(x0, y0, x1 - x0, y1 - y0);
    std::vector<cv::Mat> channels;  // grey, or intensity + the two opponent channels
    if (kind_ == Kind::OpponentSift) {
      // One pass over the BGR crop: rows = O3 = (R+G+B)/3, O1 = (R-G)/2 + 127.5, O2 = (R+G-2B)/4 + 127.5.
      static const cv::Matx34f kOpponent(1.f / 3, 1.f / 3, 1.f / 3, 0.f,  //
                                         0.f, -0.5f, 0.5f, 127.5f,        //
                                         -0.5f, 0.25f, 0.25f, 127.5f);
      cv::Mat opponent;
      cv::transform(colour(crop), opponent, kOpponent);
      cv::split(opponent, channels);
    } else {
      cv::Mat grey;
      cv::cvtColor(colour(crop), grey, cv::COLOR_BGR2GRAY);
      channels.push_back(grey);
    }
    if (options_.mask_background)
      for (cv::Mat& c : channels) fillBackground(view.mask, colour.size(), crop, c);
    for (Candidate& c : candidates) c.pixel -= cv::Point2f(float(x0), float(y0));

    std::vector<std::uint8_t> ok(candidates.size(), 1);
    cv::Mat rows(int(candidates.size()), dims(), s.rows.type(), cv::Scalar(0));
    const int per_channel = dims() / int(channels.size());
    for (std::size_t c = 0; c < channels.size(); ++c) {
      std::vector<std::uint8_t> ok_c(candidates.size(), 0);
      cv::Mat rows_c(int(candidates.size()), per_channel, s.rows.type(), cv::Scalar(0));
      try {
        describe(channels[c], candidates, rows_c, ok_c);
      } catch (const cv::Exception& e) {
        throw Error("reid", name_ + ": OpenCV failed on a person view: " + e.err);
      }
      rows_c.copyTo(rows.colRange(int(c) * per_channel, int(c + 1) * per_channel));
      for (std::size_t k = 0; k < ok.size(); ++k) ok[k] = ok[k] && ok_c[k];
    }
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (!ok[k]) continue;
      const int j = candidates[k].joint;
      rows.row(int(k)).copyTo(s.rows.row(j));
      s.valid[std::size_t(j)] = 1;
    }
    return s;
  }

 private:
  void checkView(const PersonView& view) const {
    const Frame& f = view.frame;
    const std::string src = f.source.empty() ? "reid" : f.source;
    if (f.color.empty()) throw Error(src, name_ + " needs the colour image; the person view has none");
    if (f.color.type() != CV_8UC3) throw Error(src, "colour image of the person view is not 8-bit BGR");
    const Intrinsics& K = f.color_intrinsics;
    if (K.width != f.color.cols || K.height != f.color.rows)
      throw Error(src, "colour intrinsics are for " + std::to_string(K.width) + "x" + std::to_string(K.height) +
                           " but the colour image is " + std::to_string(f.color.cols) + "x" + std::to_string(f.color.rows));
    if (view.mask.empty()) throw Error(src, "person view has no mask");
    if (view.mask.type() != CV_8UC1) throw Error(src, "person mask is not 8-bit single-channel");
    const cv::Size expected = f.depth.empty() ? f.color.size() : f.depth.size();
    if (view.mask.size() != expected && view.mask.size() != f.color.size())
      throw Error(src, "person mask is " + std::to_string(view.mask.cols) + "x" + std::to_string(view.mask.rows) +
                           ", not the depth image's " + std::to_string(expected.width) + "x" + std::to_string(expected.height));
  }

  // reid.mask_background: the crop's pixels off the person's mask (the mask itself, not widened)
  // take the mean grey of its pixels on the mask, so that a pattern reaching over the silhouette
  // sees the person's outline against a plain surround instead of whatever is behind the person
  // (which differs between gallery and probe). A crop with no mask pixel is left as it is.
  static void fillBackground(const cv::Mat& mask, cv::Size colour, const cv::Rect& crop, cv::Mat& grey) {
    cv::Mat on;
    if (mask.size() == colour) {
      on = mask(crop) != 0;
    } else {
      // A depth-grid mask: nearest neighbour (the same pixels as onMask's at 2:1).
      cv::Mat full;
      cv::resize(mask, full, colour, 0, 0, cv::INTER_NEAREST);
      on = full(crop) != 0;
    }
    if (cv::countNonZero(on) == 0) return;
    const double mean = cv::mean(grey, on)[0];
    grey.setTo(cv::Scalar(std::round(mean)), ~on);
  }

  // One row of `rows` per candidate (crop coordinates); ok[k] = 1 where the descriptor exists.
  void describe(const cv::Mat& grey, const std::vector<Candidate>& cand, cv::Mat& rows, std::vector<std::uint8_t>& ok) const {
    if (kind_ == Kind::Brief || kind_ == Kind::Freak) {
      const BoxSampler sampler(grey);
      for (std::size_t k = 0; k < cand.size(); ++k) {
        std::uint8_t* out = rows.ptr<std::uint8_t>(int(k));
        if (kind_ == Kind::Brief)
          Brief::describe(sampler, cand[k].pixel, cand[k].radius, out);
        else
          Freak::describe(sampler, cand[k].pixel, cand[k].radius, 0.0, out);
        ok[k] = 1;
      }
      return;
    }

    if (kind_ == Kind::Orb || kind_ == Kind::Akaze) {
      for (std::size_t k = 0; k < cand.size(); ++k) ok[k] = describeResampled(grey, cand[k], rows.row(int(k)));
      return;
    }

    // SIFT and BRISK: one compute() on the crop; the candidate index rides in KeyPoint::class_id.
    std::vector<cv::KeyPoint> kps;
    for (std::size_t k = 0; k < cand.size(); ++k) {
      if (siftLike(kind_)) {
        const double size = std::max(kSiftMinSize, cand[k].radius * kSiftSizePerRadius);
        const int layers = int(std::lround(3.0 * std::log2(size / kSiftBaseSize)));  // octave * 3 + layer
        const int octave = layers < 1 ? 0 : std::min(6, (layers - 1) / 3);
        const int layer = std::clamp(layers - 3 * octave, 0, 3);
        // KeyPoint::octave packs octave | layer << 8 as the SIFT detector does; angle 0: upright.
        kps.emplace_back(cand[k].pixel, float(size), 0.0f, 0.0f, octave | (layer << 8), int(k));
      } else {  // BRISK ignores the angle given: it always estimates the orientation
        kps.emplace_back(cand[k].pixel, float(cand[k].radius / kBriskReachPerSize), -1.0f, 0.0f, 0, int(k));
      }
    }
    if (kps.empty()) return;
    cv::Mat desc;
    if (kind_ == Kind::Brisk) {
      // BRISK builds its rotated, scaled pattern tables on construction (~0.4 s): one instance for
      // the process. Its compute() only reads them, but OpenCV promises nothing about concurrent
      // calls on one object: a lock.
      static std::mutex mutex;
      static const cv::Ptr<cv::BRISK> brisk = cv::BRISK::create();
      const std::lock_guard<std::mutex> lock(mutex);
      brisk->compute(grey, kps, desc);
    } else {
      cv::SIFT::create()->compute(grey, kps, desc);
    }
    if (desc.rows != int(kps.size()) || (!kps.empty() && (desc.cols != rows.cols || desc.type() != rows.type())))
      throw Error("reid", name_ + ": OpenCV returned " + std::to_string(desc.rows) + "x" + std::to_string(desc.cols) +
                              " descriptors for " + std::to_string(kps.size()) + " keypoints");
    for (std::size_t i = 0; i < kps.size(); ++i) {
      // compute() drops keypoints it cannot describe (near the border): match the rest back.
      const long k = long(kps[i].class_id);
      if (k < 0 || k >= long(cand.size())) continue;
      desc.row(int(i)).copyTo(rows.row(int(k)));
      ok[std::size_t(k)] = 1;
    }
  }

  // ORB and AKAZE follow a keypoint's size only in steps (ORB: pyramid levels 1.2 apart; AKAZE: an
  // integer sampling step, so 10, 20, 30 px half-widths at octave 0). Instead, the joint's
  // neighbourhood is resampled so that r becomes the method's native radius at its finest level
  // (ORB: the 31 x 31 patch, half-side 15.5; AKAZE: level 0 with sampling step 2, half-width 20,
  // the size its detector gives a level-0 keypoint), and described there: the patch then follows
  // r continuously, as eq. 4.1 intends. False when the method cannot describe it (near the border).
  bool describeResampled(const cv::Mat& grey, const Candidate& c, cv::Mat row) const {
    const double native = kind_ == Kind::Orb ? kOrbHalfPatch : kAkazeNativeHalfWidth;
    const double f = native / c.radius;  // crop px -> resampled px
    const double reach = cropReach(kind_, c.radius);
    // The neighbourhood, completed by reflection where it leaves the crop: the disc of radius r is
    // inside the image (checked before), only the margin ORB and AKAZE want around it may not be.
    const cv::Rect region(int(std::floor(c.pixel.x - reach)), int(std::floor(c.pixel.y - reach)),
                          int(std::ceil(2 * reach)) + 2, int(std::ceil(2 * reach)) + 2);
    const cv::Rect inside = region & cv::Rect(0, 0, grey.cols, grey.rows);
    if (inside.area() == 0) return false;
    cv::Mat neighbourhood;
    cv::copyMakeBorder(grey(inside), neighbourhood, inside.y - region.y, region.br().y - inside.br().y,
                       inside.x - region.x, region.br().x - inside.br().x, cv::BORDER_REFLECT_101);
    const cv::Size size(std::max(1, int(std::lround(region.width * f))), std::max(1, int(std::lround(region.height * f))));
    cv::Mat patch;
    cv::resize(neighbourhood, patch, size, 0, 0, f < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    const double fx = double(size.width) / region.width, fy = double(size.height) / region.height;
    const cv::Point2f p(float((c.pixel.x - region.x + 0.5) * fx - 0.5), float((c.pixel.y - region.y + 0.5) * fy - 0.5));
    std::vector<cv::KeyPoint> kps;
    cv::Ptr<cv::Feature2D> detector;
    if (kind_ == Kind::Orb) {
      kps.emplace_back(p, float(2 * kOrbHalfPatch), 0.0f, 0.0f, 0, 0);  // level 0, angle 0: upright
      detector = cv::ORB::create(1, 1.2f, 1);
    } else {
      // AKAZE::compute reads the evolution level from KeyPoint::class_id and the octave from
      // KeyPoint::octave (as its detector writes them): level 0 of octave 0, sampling step
      // round(size / 2) = 2. It does not check the image border: the grid must fit.
      const double half = kAkazeNativeHalfWidth + 2.0;
      if (p.x - half < 0 || p.y - half < 0 || p.x + half > patch.cols - 1 || p.y + half > patch.rows - 1) return false;
      kps.emplace_back(p, float(kAkazeNativeHalfWidth / kAkazeHalfWidthSteps * 2.0), 0.0f, 0.0f, 0, 0);
      // One octave of one sublevel: level 0 (esigma 1.6, the same whatever the sublevel count) is
      // the only one described, and the diffusion of the coarser levels would cost 20x more.
      detector = cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, 0.001f, 1, 1);
    }
    cv::Mat desc;
    detector->compute(patch, kps, desc);
    if (kps.size() != 1 || desc.rows != 1) return false;  // ORB drops keypoints 31 px from the border
    if (desc.cols != row.cols || desc.type() != row.type())
      throw Error("reid", name_ + ": OpenCV returned " + std::to_string(desc.cols) + " columns, not " + std::to_string(row.cols));
    desc.copyTo(row);
    return true;
  }

  Kind kind_;
  std::string name_;
  ReidOptions options_;
};

}  // namespace

std::unique_ptr<Extractor> make2dExtractor(const ReidOptions& options) {
  for (Kind k : {Kind::Sift, Kind::OpponentSift, Kind::Orb, Kind::Brisk, Kind::Akaze, Kind::Brief, Kind::Freak})
    if (options.method == kindName(k)) return std::make_unique<Descriptor2d>(k, options);
  return nullptr;
}

}  // namespace rgbd_people::reid::detail
