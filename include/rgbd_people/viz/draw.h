// Drawing detections and tracks on images, colouring depth images, writing annotated PNGs.
#pragma once

#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/core/track.h"

namespace rgbd_people {

/// A stable, saturated BGR colour for a track id (the same id always gets the same colour, and
/// consecutive ids get well separated hues). Negative ids get grey. Never white or black.
cv::Scalar colorForId(int id);

/// Colour used for detection boxes: green for boxes with an image (HOG) confidence, orange for
/// depth-only ones.
cv::Scalar detectionColor(const Detection& detection);

/// Draws each detection's box with its confidence and distance ("0.73 2.4m": distance = |camera_xyz|)
/// on `image`; labels are kept inside the image and moved so that they do not overlap (CV_8UC3 BGR; a CV_8UC1 image is converted to BGR in place). Occluded detections are
/// drawn with a dashed box. Boxes with non-finite coordinates are skipped. Throws Error("draw", ...)
/// for an empty image or another type.
void drawDetections(cv::Mat& image, const DetectionFrame& frame);

/// Draws candidates the classifier rejected (under the threshold): thin dashed grey boxes with their
/// confidence in grey, so that they cannot be taken for detections. Same checks as drawDetections.
void drawRejectedCandidates(cv::Mat& image, const std::vector<Detection>& rejected);

/// One line of a picture's key: a box sample (colour, solid / dashed / thin) and what it means.
struct KeyEntry {
  cv::Scalar color;
  enum class Style { Solid, Dashed, Thin, Dot } style = Style::Solid;
  std::string text;
};
/// The key of drawDetections (and drawRejectedCandidates when `with_candidates`).
std::vector<KeyEntry> detectionKey(bool with_candidates = false);
/// The key of drawTracks (and of drawSkeleton's joint colours when `with_skeletons`).
std::vector<KeyEntry> trackKey(bool with_skeletons = false);
/// The key of `skeleton draw`: detection boxes, bones, joint states.
std::vector<KeyEntry> skeletonKey();
/// Draws `entries` as a key in the bottom-left corner on a dark translucent panel (scaled with the
/// image; lines that do not fit are dropped). Throws Error("draw", ...) like drawDetections.
void drawKey(cv::Mat& image, const std::vector<KeyEntry>& entries);

/// Draws each track's box in colorForId(id) with "id <n> <distance>m": solid for validated, thin for
/// new, dashed for occluded or not visible in this frame; deleted tracks are not drawn.
void drawTracks(cv::Mat& image, const TrackFrame& frame);

/// Colour of a joint state in drawSkeleton: Tracked green, Inferred yellow, NotTracked red.
cv::Scalar jointStateColor(JointState state);

/// Draws a skeleton (camera optical frame) projected with `intrinsics` (those of `image`: the colour
/// intrinsics on a colour image, the depth intrinsics on a depth picture): bones in `bone_color`
/// (solid between two Tracked joints, dashed when an end is Inferred, not drawn when an end is
/// NotTracked; each bone over a black outline, so that it stands out on colour and depth pictures
/// alike), joints as dots in jointStateColor. Joints behind the camera or non-finite are skipped. Throws Error("draw", ...) like drawDetections.
void drawSkeleton(cv::Mat& image, const Skeleton& skeleton, const Intrinsics& intrinsics, const cv::Scalar& bone_color);

/// A visible BGR picture of a depth image: CV_32FC1 metres (NaN, Inf and <= 0 = missing) or CV_16UC1
/// millimetres (0 = missing). Depths in [min_depth, max_depth] are mapped near = red to far = blue
/// (OpenCV's JET colour map); missing pixels are black. With max_depth <= min_depth the range of the
/// valid pixels is used. Throws Error("depthToColor", ...) for another type.
cv::Mat depthToColor(const cv::Mat& depth, double min_depth = 0.0, double max_depth = 0.0);

/// Writes `image` (8-bit, 1, 3 or 4 channels) as a PNG through AtomicFile: nothing appears at
/// `path` unless the whole file was written. `path` must end in ".png". Throws Error(path, ...).
void writeAnnotatedPng(const std::string& path, const cv::Mat& image);

}  // namespace rgbd_people
