// Depth + colour image pairs in a folder (PNG / TIFF / JPG), e.g. OpenNI / PCL grabber TIFFs or
// TUM RGB-D style folders. Layouts, pairing, units and intrinsics: docs/formats-images.md.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rgbd_people/io/frame_source.h"
#include "rgbd_people/io/options.h"

namespace rgbd_people {

/// One frame's files.
struct ImagePairFiles {
  std::string depth;          ///< path of the depth image
  std::string color;          ///< path of the colour image; empty for a depth-only sequence
  std::optional<double> stamp;  ///< from the associations file or the file name, seconds
};

/// One line of a TUM RGB-D associations file: "stamp_rgb rgb_file stamp_depth depth_file".
struct Association {
  double color_stamp = 0.0;
  std::string color;
  double depth_stamp = 0.0;
  std::string depth;
  int line = 0;  ///< 1-based line number in the file, for messages
};

/// Parses an associations file held in memory: one pair per line, 4 whitespace-separated fields
/// "stamp_rgb rgb_path stamp_depth depth_path"; blank lines and lines starting with '#' are
/// skipped. Throws Error(source, "line N: ...") for a wrong field count or a non-finite stamp, and
/// for a file with no pairs.
std::vector<Association> parseAssociations(const std::string& text, const std::string& source);

/// Time stamp encoded in a file name stem (without extension and "_depth"/"_rgb" suffix):
/// "...YYYYMMDDTHHMMSS[.ffffff]..." (UTC, e.g. frame_20121214T142255.814212) or a plain decimal with a
/// fractional part ("1305031102.175304"). Returns nullopt when the stem holds no stamp.
std::optional<double> stampFromName(const std::string& stem);

/// Natural order of names: runs of digits compare by value ("2" < "10"), the rest byte-wise.
bool naturalLess(const std::string& a, const std::string& b);

/// `k` fitted to an image of width x height: unchanged when the size matches, resized when the
/// aspect ratio is the same, else Error(source, ...).
Intrinsics fitIntrinsics(const Intrinsics& k, int width, int height, const std::string& source);
/// The intrinsics of a width x height image read with `options`: options.intrinsics (fitted with
/// fitIntrinsics, or taken at the image's size when options.intrinsics_any_size), else `fallback`
/// fitted. Throws Error(source, ...) as fitIntrinsics.
Intrinsics sourceIntrinsics(const SourceOptions& options, const Intrinsics& fallback, int width, int height,
                            const std::string& source);

/// The camera intrinsics a folder source uses before fitting to the image size:
/// options.intrinsics > options.intrinsics_file > <folder>/intrinsics.yaml > <folder>/camera.yaml;
/// nullopt when none applies (callers then use the Kinect v1 defaults of options.io).
std::optional<Intrinsics> findIntrinsics(const std::string& folder, const SourceOptions& options);

/// 16-bit (or 32-bit float, metres) depth image to CV_32FC1 metres, NaN where missing.
/// CV_16UC1: value * depth_scale, 0 -> NaN. CV_32FC1: metres as they are, <= 0 or non-finite -> NaN;
/// refused when a value exceeds 100 (probably millimetres). Anything else (8-bit, several channels,
/// other types) -> Error(source, ...).
cv::Mat depthImageToMetres(const cv::Mat& image, double depth_scale, const std::string& source);

/// 8-bit grey, BGR or BGRA image to BGR CV_8UC3; other types -> Error(source, ...).
cv::Mat colorImageToBgr(const cv::Mat& image, const std::string& source);

/// Decodes one pair from memory (cv::imdecode): `depth_bytes` as a depth image file, `color_bytes`
/// (empty = depth only) as a colour image file. The frame gets options.intrinsics, else
/// `camera` when given, else the Kinect v1 defaults of options.io, fitted to each image size.
/// Throws Error(source, ...) for undecodable data, wrong image types or mismatched sizes.
Frame decodeImagePair(const std::string& depth_bytes, const std::string& color_bytes, const std::string& source,
                      const SourceOptions& options = {},
                      const std::optional<Intrinsics>& camera = std::nullopt);

/// A folder of depth (+ colour) image pairs, read lazily, seekable.
class ImagePairSource : public FrameSource {
 public:
  /// Lists and pairs the folder's images (or reads options.associations_file); throws Error naming the
  /// folder or file for a missing or empty folder, an unknown layout, unpaired images, duplicate frames,
  /// a missing file named by the associations file, or invalid intrinsics.
  ImagePairSource(const std::string& path, const SourceOptions& options = {});

  std::string name() const override { return path_; }
  std::optional<std::size_t> frameCount() const override { return pairs_.size(); }
  bool next(Frame& frame) override;
  bool seekable() const override { return true; }
  void seek(std::size_t index) override;

  /// The frames' files in sequence order.
  const std::vector<ImagePairFiles>& pairs() const { return pairs_; }
  /// True when the sequence has no colour images.
  bool depthOnly() const { return depth_only_; }

 private:
  std::string path_;
  SourceOptions options_;
  std::optional<Intrinsics> camera_;
  std::vector<ImagePairFiles> pairs_;
  bool depth_only_ = false;
  std::size_t next_ = 0;
};

}  // namespace rgbd_people
