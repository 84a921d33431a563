// Raw Kinect v1 disparity PGM reader (docs/formats-images.md, "Disparity PGM").
#include "rgbd_people/io/disparity_pgm.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/image_pairs.h"

namespace fs = std::filesystem;

namespace rgbd_people {
namespace {

constexpr int kMaxSide = 1 << 15;
constexpr long long kMaxPixels = 1LL << 26;

bool isSpace(std::uint8_t c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

/// Reads one header integer: skips whitespace and '#' comments, then decimal digits.
long long headerNumber(const std::uint8_t* data, std::size_t size, std::size_t& pos, const char* field,
                       const std::string& source) {
  while (pos < size) {
    if (isSpace(data[pos])) {
      ++pos;
    } else if (data[pos] == '#') {
      while (pos < size && data[pos] != '\n' && data[pos] != '\r') ++pos;
    } else {
      break;
    }
  }
  if (pos >= size) throw Error(source, std::string("PGM header ends before the ") + field);
  if (data[pos] < '0' || data[pos] > '9')
    throw Error(source, std::string("PGM header: the ") + field + " is not a positive decimal number");
  long long value = 0;
  while (pos < size && data[pos] >= '0' && data[pos] <= '9') {
    value = value * 10 + (data[pos] - '0');
    if (value > 1000000000LL) throw Error(source, std::string("PGM header: the ") + field + " is too large");
    ++pos;
  }
  if (pos < size && !isSpace(data[pos]) && data[pos] != '#')
    throw Error(source, std::string("PGM header: unexpected character after the ") + field);
  return value;
}

}  // namespace

PgmImage parsePgm(const std::uint8_t* data, std::size_t size, const std::string& source, PgmByteOrder order) {
  if (size < 2 || data[0] != 'P' || data[1] != '5') {
    if (size >= 2 && data[0] == 'P' && data[1] == '2')
      throw Error(source, "ASCII (P2) PGM is not supported; expected binary P5");
    throw Error(source, "not a binary PGM (the file does not start with \"P5\")");
  }
  std::size_t pos = 2;
  if (pos >= size || !(isSpace(data[pos]) || data[pos] == '#'))
    throw Error(source, "PGM header: no whitespace after \"P5\"");
  const long long width = headerNumber(data, size, pos, "width", source);
  const long long height = headerNumber(data, size, pos, "height", source);
  const long long maxval = headerNumber(data, size, pos, "maxval", source);
  if (width < 1 || width > kMaxSide || height < 1 || height > kMaxSide || width * height > kMaxPixels)
    throw Error(source, "PGM header: image size " + std::to_string(width) + "x" + std::to_string(height) +
                            " is out of range (1.." + std::to_string(kMaxSide) + " per side)");
  if (maxval < 1 || maxval > 65535)
    throw Error(source, "PGM header: maxval " + std::to_string(maxval) + " is out of range 1..65535");
  // Exactly one whitespace byte separates the header from the samples.
  if (pos >= size) throw Error(source, "PGM header is not followed by any image data");
  if (!isSpace(data[pos])) throw Error(source, "PGM header: maxval is not followed by whitespace");
  ++pos;

  const std::size_t bytes_per_sample = maxval < 256 ? 1 : 2;
  const std::size_t expected = static_cast<std::size_t>(width * height) * bytes_per_sample;
  const std::size_t available = size - pos;
  if (available < expected)
    throw Error(source, "truncated: header says " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                            std::to_string(bytes_per_sample) + " byte(s) per sample (" + std::to_string(expected) +
                            " bytes) but the file holds " + std::to_string(available) + " bytes of data");
  if (available > expected)
    throw Error(source, std::to_string(available - expected) + " unexpected bytes after the image data");

  PgmImage image;
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.maxval = static_cast<int>(maxval);
  image.samples.create(image.height, image.width, CV_16UC1);
  const std::uint8_t* in = data + pos;
  const bool little = order == PgmByteOrder::LittleEndian;
  for (int r = 0; r < image.height; ++r) {
    auto* out = image.samples.ptr<std::uint16_t>(r);
    for (int c = 0; c < image.width; ++c) {
      std::uint16_t v;
      if (bytes_per_sample == 1) {
        v = *in++;
      } else {
        v = little ? static_cast<std::uint16_t>(in[0] | (in[1] << 8)) : static_cast<std::uint16_t>((in[0] << 8) | in[1]);
        in += 2;
      }
      if (v > maxval)
        throw Error(source, "sample " + std::to_string(v) + " at row " + std::to_string(r) + ", column " +
                                std::to_string(c) + " exceeds maxval " + std::to_string(maxval) +
                                (bytes_per_sample == 2 ? " (wrong byte order?)" : ""));
      out[c] = v;
    }
  }
  return image;
}

cv::Mat disparityToDepth(const cv::Mat& raw, const IoOptions& io) {
  if (!std::isfinite(io.disparity_a)) throw Error("io.disparity_a", "must be a finite number");
  if (!std::isfinite(io.disparity_b)) throw Error("io.disparity_b", "must be a finite number");
  if (raw.type() != CV_16UC1) throw Error("disparityToDepth", "raw disparity must be CV_16UC1");
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  cv::Mat depth(raw.rows, raw.cols, CV_32FC1);
  // One lookup table over all 65536 raw values: the same z for the same raw value everywhere.
  std::vector<float> table(65536);
  for (int v = 0; v < 65536; ++v) {
    const double z = 1.0 / (io.disparity_a * v + io.disparity_b);
    table[v] = (v == io.disparity_invalid || !std::isfinite(z) || z <= 0 ||
                z > static_cast<double>(std::numeric_limits<float>::max()))
                   ? kNaN
                   : static_cast<float>(z);
  }
  for (int r = 0; r < raw.rows; ++r) {
    const auto* in = raw.ptr<std::uint16_t>(r);
    auto* out = depth.ptr<float>(r);
    for (int c = 0; c < raw.cols; ++c) out[c] = table[in[c]];
  }
  return depth;
}

Intrinsics rotateIntrinsicsClockwise(const Intrinsics& k) {
  // Clockwise: new(u', v') = old(u = v', v = H - 1 - u').
  Intrinsics r;
  r.width = k.height;
  r.height = k.width;
  r.fx = k.fy;
  r.fy = k.fx;
  r.cx = (k.height - 1) - k.cy;
  r.cy = k.cx;
  return r;
}

Frame decodeDisparityPgm(const std::uint8_t* data, std::size_t size, const std::string& source,
                         const SourceOptions& options, PgmByteOrder order,
                         const std::optional<Intrinsics>& default_intrinsics) {
  const PgmImage image = parsePgm(data, size, source, order);
  const Intrinsics camera = options.intrinsics   ? *options.intrinsics
                            : default_intrinsics ? *default_intrinsics
                                                 : kinectIntrinsics(options.io);
  Frame frame;
  frame.index = 0;
  frame.source = source;
  frame.depth = disparityToDepth(image.samples, options.io);
  frame.depth_intrinsics = sourceIntrinsics(options, camera, image.width, image.height, source);
  if (options.rotate90) {
    cv::Mat rotated;
    cv::rotate(frame.depth, rotated, cv::ROTATE_90_CLOCKWISE);
    frame.depth = rotated;
    frame.depth_intrinsics = rotateIntrinsicsClockwise(frame.depth_intrinsics);
  }
  return frame;
}

DisparityPgmSource::DisparityPgmSource(const std::string& path, const SourceOptions& options, PgmByteOrder order)
    : path_(path), options_(options), order_(order) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path, "no such file or folder");
  std::string folder;
  if (fs::is_directory(path, ec)) {
    folder = path;
    for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path& p = it->path();
      std::string ext = p.extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      std::error_code ec2;
      if (ext == ".pgm" && p.filename().string()[0] != '.' && fs::is_regular_file(p, ec2)) files_.push_back(p.string());
    }
    if (ec) throw Error(path, "cannot list folder: " + ec.message());
    if (files_.empty()) throw Error(path, "no .pgm files in the folder");
    std::sort(files_.begin(), files_.end(), [](const std::string& a, const std::string& b) {
      return naturalLess(fs::path(a).filename().string(), fs::path(b).filename().string());
    });
  } else {
    files_.push_back(path);
    folder = fs::path(path).parent_path().string();
    if (folder.empty()) folder = ".";
  }
  intrinsics_ = findIntrinsics(folder, options);

  bool all_stamped = true;
  std::vector<double> stamps;
  for (const std::string& f : files_) {
    const auto stamp = stampFromName(fs::path(f).stem().string());
    if (!stamp) {
      all_stamped = false;
      break;
    }
    stamps.push_back(*stamp);
  }
  for (std::size_t i = 0; i < files_.size(); ++i)
    stamps_.push_back(all_stamped ? stamps[i] : static_cast<double>(i) * options.io.default_frame_period);
}

bool DisparityPgmSource::next(Frame& frame) {
  if (next_ >= files_.size()) return false;
  const std::size_t index = next_++;
  const std::string bytes = readFile(files_[index]);
  Frame f = decodeDisparityPgm(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), files_[index],
                               options_, order_, intrinsics_);
  f.index = static_cast<std::int64_t>(index);
  f.stamp = stamps_[index];
  f.validate();
  frame = std::move(f);
  return true;
}

void DisparityPgmSource::seek(std::size_t index) {
  if (index > files_.size())
    throw Error(path_, "cannot seek to frame " + std::to_string(index) + ": the sequence has " +
                           std::to_string(files_.size()) + " frames");
  next_ = index;
}

}  // namespace rgbd_people
