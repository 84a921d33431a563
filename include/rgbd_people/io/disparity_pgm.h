// Raw Kinect v1 disparity images stored as binary PGM (Freiburg RGB-D People dataset).
// Format, byte order and rotation: docs/formats-images.md, "Disparity PGM".
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rgbd_people/io/frame_source.h"
#include "rgbd_people/io/options.h"

namespace rgbd_people {

/// Byte order of 16-bit PGM samples. The PGM specification says big-endian (most significant byte
/// first); the Freiburg RGB-D People files are little-endian, so little-endian is the default.
enum class PgmByteOrder { LittleEndian, BigEndian };

/// A decoded binary (P5) PGM.
struct PgmImage {
  int width = 0;
  int height = 0;
  int maxval = 0;    ///< 1..65535; below 256 the file has one byte per sample, else two
  cv::Mat samples;   ///< CV_16UC1, height x width, the raw sample values (<= maxval)
};

/// Parses a binary P5 PGM from memory. The header is "P5", width, height, maxval separated by
/// whitespace, with '#' comments to the end of the line allowed between fields, then exactly one
/// whitespace byte and width*height samples. Throws Error(source, ...) for a bad magic number, a
/// malformed or out-of-range header field, truncated data, trailing bytes or a sample above maxval.
PgmImage parsePgm(const std::uint8_t* data, std::size_t size, const std::string& source,
                  PgmByteOrder order = PgmByteOrder::LittleEndian);

/// Raw Kinect v1 disparity (CV_16UC1) to metric depth (CV_32FC1, metres):
/// z = 1 / (io.disparity_a * raw + io.disparity_b); raw == io.disparity_invalid, z <= 0 and
/// non-finite z give NaN. Throws Error("io.disparity_a" / "io.disparity_b", ...) for non-finite
/// coefficients.
cv::Mat disparityToDepth(const cv::Mat& raw, const IoOptions& io);

/// Intrinsics of an image rotated by 90 degrees clockwise (what rotate90 does): the new image is
/// height x width, fx' = fy, fy' = fx, cx' = height - 1 - cy, cy' = cx.
Intrinsics rotateIntrinsicsClockwise(const Intrinsics& k);

/// Decodes one disparity PGM held in memory into a depth-only Frame (index 0, stamp 0).
/// Intrinsics: options.intrinsics, else `default_intrinsics` when given, else the Kinect v1 defaults
/// (options.io), fitted to the image size (same aspect ratio required), then rotated with the image
/// when options.rotate90 is set.
Frame decodeDisparityPgm(const std::uint8_t* data, std::size_t size, const std::string& source,
                         const SourceOptions& options = {}, PgmByteOrder order = PgmByteOrder::LittleEndian,
                         const std::optional<Intrinsics>& default_intrinsics = std::nullopt);

/// A single .pgm file or a folder of them (sorted by name, natural order) as a depth-only sequence.
/// Stamps: parsed from the file names when every name holds one (see docs), else
/// index * io.default_frame_period. Intrinsics precedence: options.intrinsics > options.intrinsics_file >
/// intrinsics.yaml / camera.yaml in the folder > Kinect v1 defaults.
class DisparityPgmSource : public FrameSource {
 public:
  DisparityPgmSource(const std::string& path, const SourceOptions& options = {},
                     PgmByteOrder order = PgmByteOrder::LittleEndian);

  std::string name() const override { return path_; }
  std::optional<std::size_t> frameCount() const override { return files_.size(); }
  bool next(Frame& frame) override;
  bool seekable() const override { return true; }
  void seek(std::size_t index) override;

  /// The files of the sequence, in order.
  const std::vector<std::string>& files() const { return files_; }

 private:
  std::string path_;
  SourceOptions options_;
  PgmByteOrder order_;
  std::optional<Intrinsics> intrinsics_;
  std::vector<std::string> files_;
  std::vector<double> stamps_;
  std::size_t next_ = 0;
};

}  // namespace rgbd_people
