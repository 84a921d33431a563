// PCD (Point Cloud Library file format v0.7) reader and writer, without PCL (docs/formats-pcd.md).
#pragma once

#include <Eigen/Core>
#include <opencv2/core/matx.hpp>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/io/frame_source.h"

namespace rgbd_people {

/// The three DATA kinds of PCD v0.7.
enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

/// "ascii", "binary" or "binary_compressed".
const char* pcdEncodingName(PcdEncoding encoding);

/// One FIELDS entry of a PCD header.
struct PcdField {
  std::string name;   ///< e.g. "x", "rgb", "normal_x"; "_" is padding
  int size = 4;       ///< bytes per element: 1, 2, 4 or 8 (F: 4 or 8)
  char type = 'F';    ///< 'F' float, 'U' unsigned, 'I' signed integer
  int count = 1;      ///< elements per point
};

/// An unorganized (or flattened) cloud: one entry per point, row-major for organized clouds.
struct PointCloudXYZRGB {
  std::vector<Eigen::Vector3f> xyz;  ///< as stored in the file (NaN for missing points)
  std::vector<cv::Vec3b> bgr;        ///< same length as xyz, or empty when the file has no colour
  /// The `label` field (PCL's PointXYZL / PointXYZRGBL: U 4): same length as xyz, or empty.
  std::vector<std::uint32_t> label;
};

/// A parsed PCD file. Only x, y, z, the colour (`rgb` or `rgba`) and `label` are kept; other fields
/// are listed in `fields` but their values are dropped.
struct PcdCloud {
  std::string source;             ///< file name (or buffer name) for messages
  std::vector<PcdField> fields;   ///< FIELDS/SIZE/TYPE/COUNT of the header
  int width = 0;                  ///< WIDTH
  int height = 0;                 ///< HEIGHT (1 = unorganized)
  Pose viewpoint = Pose::Identity();  ///< VIEWPOINT (tx ty tz qw qx qy qz) as a pose
  PcdEncoding encoding = PcdEncoding::Binary;  ///< DATA kind the file used
  PointCloudXYZRGB cloud;         ///< width * height points
  /// Header comment lines (the text after '#', trimmed), in order; the writer's own first line
  /// ("# .PCD v0.7 - Point Cloud Data file format") is not one of them.
  std::vector<std::string> comments;

  bool organized() const { return height > 1; }
  bool hasColor() const { return !cloud.bgr.empty(); }
  bool hasLabel() const { return !cloud.label.empty(); }
  std::size_t size() const { return cloud.xyz.size(); }
};

/// Parses a whole PCD file held in memory (the fuzz entry point). `source` names it in errors.
/// Throws Error(source, problem) for any inconsistent header, unsupported field layout or
/// truncated / corrupt data.
PcdCloud parsePcd(std::string_view bytes, const std::string& source);
/// The same into `cloud`, reusing its vectors and `scratch` (decompression buffer) between calls.
void parsePcdInto(std::string_view bytes, const std::string& source, PcdCloud& cloud, std::string& scratch);

/// Reads and parses a .pcd file. Throws Error(path, ...) when it is missing or bad.
PcdCloud readPcdFile(const std::string& path);

/// Converts an organized cloud (HEIGHT > 1) into a Frame: `points` (CV_32FC3, a point with any
/// non-finite coordinate becomes NaN in all three), `depth` (its z, NaN where missing or z <= 0),
/// `color` (BGR, empty without a colour field), intrinsics (options.intrinsics if given, resized to
/// the cloud when its size differs; else estimated from the points; else the Kinect v1 defaults of
/// options.io scaled to the cloud), `sensor_pose` (the VIEWPOINT when it is not the identity) and
/// `stamp` (from a PCL grabber file name, frame_YYYYMMDDTHHMMSS.ffffff.pcd, as UTC; else
/// index * options.io.default_frame_period). Throws Error for an unorganized cloud.
Frame pcdToFrame(const PcdCloud& cloud);
Frame pcdToFrame(const PcdCloud& cloud, const SourceOptions& options, std::int64_t index = 0);
/// The same into `frame`, reusing its image buffers when `frame` is their only holder.
void pcdToFrameInto(const PcdCloud& cloud, const SourceOptions& options, std::int64_t index, Frame& frame);

/// Seconds since the epoch (UTC) of a PCL grabber time stamp "YYYYMMDDTHHMMSS[.ffffff]" found in
/// the file name of `path` (folders ignored); nullopt when the name holds none.
std::optional<double> pcdStampFromName(const std::string& path);

/// Builds the PCD cloud written for a frame: its `points` when present, else its depth
/// back-projected with depth_intrinsics; colour from `color` when it has the same size; the
/// VIEWPOINT from sensor_pose when set. Throws Error(frame.source, ...) when there is nothing to
/// write or the colour size does not match.
PcdCloud frameToPcd(const Frame& frame);

/// Encodes a cloud as PCD v0.7 bytes: FIELDS x y z [rgba] [label] (F F F [U] [U], 4 bytes each),
/// the comments after the first header line.
/// Floats are written exactly (ascii uses 9 significant digits, "nan" for NaN).
std::string encodePcd(const PcdCloud& cloud, PcdEncoding encoding);

/// Writes `frame` as a PCD file atomically (see frameToPcd / encodePcd).
void writePcd(const std::string& path, const Frame& frame, PcdEncoding encoding = PcdEncoding::BinaryCompressed);
/// Writes a cloud as a PCD file atomically.
void writePcd(const std::string& path, const PcdCloud& cloud, PcdEncoding encoding = PcdEncoding::BinaryCompressed);

/// LZF compression (liblzf format, with back-references; the format PCD's binary_compressed uses).
std::string lzfCompress(std::string_view input);
/// LZF decompression into exactly `expected_size` bytes. Throws Error(source, ...) on corrupt or
/// truncated input or when the output size differs from `expected_size`.
std::string lzfDecompress(std::string_view input, std::size_t expected_size, const std::string& source);
/// The same into `out` (resized to expected_size, its capacity reused).
void lzfDecompressInto(std::string_view input, std::size_t expected_size, const std::string& source, std::string& out);

/// Frames from one .pcd file or a folder of them (sorted by file name; seekable). Every file must
/// hold an organized cloud. Frame i gets index i and its stamp from the file name (see pcdToFrame).
class PcdSource : public FrameSource {
 public:
  /// Throws Error(path, ...) when the path is missing, or a folder holding no .pcd file.
  explicit PcdSource(const std::string& path);
  PcdSource(const std::string& path, const SourceOptions& options);
  ~PcdSource() override;

  std::string name() const override { return path_; }
  std::optional<std::size_t> frameCount() const override { return files_.size(); }
  bool next(Frame& frame) override;
  bool seekable() const override { return true; }
  void seek(std::size_t index) override;

  /// The files, in the order they are read.
  const std::vector<std::string>& files() const { return files_; }

 private:
  std::string path_;
  std::unique_ptr<SourceOptions> options_;  // held apart so that this header needs no io/options.h
  std::vector<std::string> files_;
  std::size_t position_ = 0;
  std::string file_buffer_, data_buffer_;  // reused between frames
  PcdCloud cloud_;
};

}  // namespace rgbd_people
