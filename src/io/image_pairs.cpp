// Depth + colour image pairs in a folder (docs/formats-images.md).
#include "rgbd_people/io/image_pairs.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/intrinsics_yaml.h"

namespace fs = std::filesystem;

namespace rgbd_people {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
/// A float depth image with values above this is taken to be in some other unit than metres.
constexpr float kMaxFloatDepthMetres = 100.0f;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool isDigit(char c) { return c >= '0' && c <= '9'; }

bool isImageExtension(const std::string& ext) {
  const std::string e = lower(ext);
  return e == ".png" || e == ".tif" || e == ".tiff" || e == ".jpg" || e == ".jpeg";
}

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
long long daysFromCivil(long long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long long>(doe) - 719468;
}

int digitsValue(const std::string& s, std::size_t pos, std::size_t count) {
  int v = 0;
  for (std::size_t i = 0; i < count; ++i) v = v * 10 + (s[pos + i] - '0');
  return v;
}

bool allDigits(const std::string& s, std::size_t pos, std::size_t count) {
  if (pos + count > s.size()) return false;
  for (std::size_t i = 0; i < count; ++i)
    if (!isDigit(s[pos + i])) return false;
  return true;
}

std::string cvMessage(const cv::Exception& e) {
  std::string m = e.err.empty() ? std::string(e.what()) : e.err;
  for (char& c : m)
    if (c == '\n' || c == '\r') c = ' ';
  return m;
}

std::string depthUnits(double scale) {
  if (scale == 0.001) return "millimetres";
  std::ostringstream out;
  out << "depth in units of " << scale << " m";
  return out.str();
}

/// Only the formats the folder reader lists are decoded (also keeps the fuzzer on relevant code).
bool knownImageMagic(const std::string& bytes) {
  auto starts = [&](const char* magic, std::size_t n) { return bytes.size() >= n && bytes.compare(0, n, magic, n) == 0; };
  return starts("\x89PNG\r\n\x1a\n", 8) || starts("II*\0", 4) || starts("MM\0*", 4) || starts("\xff\xd8\xff", 3);
}

/// Largest image decoded: 2^25 pixels (e.g. 8192 x 4096), far above any RGB-D camera; keeps a forged
/// header from making the decoder allocate gigabytes.
constexpr unsigned long long kMaxPixels = 1ULL << 25;

std::uint32_t bigEndian(const std::string& b, std::size_t pos, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | static_cast<unsigned char>(b[pos + static_cast<std::size_t>(i)]);
  return v;
}

std::uint32_t tiffValue(const std::string& b, std::size_t pos, int bytes, bool little) {
  if (!little) return bigEndian(b, pos, bytes);
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[pos + static_cast<std::size_t>(i)]);
  return v;
}

/// Width and height from a PNG, JPEG or TIFF header when they can be found cheaply.
std::optional<std::pair<std::uint32_t, std::uint32_t>> headerSize(const std::string& b) {
  if (b.size() >= 24 && b[0] == '\x89' && b.compare(12, 4, "IHDR") == 0) return std::make_pair(bigEndian(b, 16, 4), bigEndian(b, 20, 4));
  if (b.size() >= 3 && static_cast<unsigned char>(b[0]) == 0xff && static_cast<unsigned char>(b[1]) == 0xd8) {
    std::size_t pos = 2;
    while (pos + 4 <= b.size()) {
      if (static_cast<unsigned char>(b[pos]) != 0xff) return std::nullopt;
      const unsigned marker = static_cast<unsigned char>(b[pos + 1]);
      if (marker == 0xff) { ++pos; continue; }
      if (marker == 0xd8 || marker == 0x01 || (marker >= 0xd0 && marker <= 0xd7)) { pos += 2; continue; }
      if (marker == 0xda || marker == 0xd9) return std::nullopt;  // scan data before any frame header
      const std::uint32_t length = bigEndian(b, pos + 2, 2);
      const bool sof = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
      if (sof && pos + 9 <= b.size()) return std::make_pair(bigEndian(b, pos + 7, 2), bigEndian(b, pos + 5, 2));
      if (length < 2) return std::nullopt;
      pos += 2 + length;
    }
    return std::nullopt;
  }
  if (b.size() >= 8 && (b[0] == 'I' || b[0] == 'M')) {
    const bool little = b[0] == 'I';
    const std::size_t ifd = tiffValue(b, 4, 4, little);
    if (ifd + 2 > b.size()) return std::nullopt;
    const std::size_t count = tiffValue(b, ifd, 2, little);
    std::uint32_t w = 0, h = 0;
    for (std::size_t i = 0; i < count && ifd + 2 + 12 * (i + 1) <= b.size(); ++i) {
      const std::size_t e = ifd + 2 + 12 * i;
      const std::uint32_t tag = tiffValue(b, e, 2, little), type = tiffValue(b, e + 2, 2, little);
      const std::uint32_t value = type == 3 ? tiffValue(b, e + 8, 2, little) : tiffValue(b, e + 8, 4, little);
      if (tag == 256) w = value;
      if (tag == 257) h = value;
    }
    if (w && h) return std::make_pair(w, h);
  }
  return std::nullopt;
}

cv::Mat decodeBytes(const std::string& bytes, const std::string& source) {
  if (bytes.empty()) throw Error(source, "empty image file");
  if (!knownImageMagic(bytes)) throw Error(source, "not a PNG, TIFF or JPEG image");
  if (const auto size = headerSize(bytes)) {
    const unsigned long long pixels = static_cast<unsigned long long>(size->first) * size->second;
    if (size->first == 0 || size->second == 0)
      throw Error(source, "image header gives a size of " + std::to_string(size->first) + "x" + std::to_string(size->second));
    if (pixels > kMaxPixels)
      throw Error(source, "image header gives " + std::to_string(size->first) + "x" + std::to_string(size->second) +
                              " pixels, more than the limit of " + std::to_string(kMaxPixels));
  }
  cv::Mat image;
  try {
    const cv::Mat buffer(1, static_cast<int>(std::min<std::size_t>(bytes.size(), std::numeric_limits<int>::max())),
                         CV_8UC1, const_cast<char*>(bytes.data()));
    image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(source, "cannot decode image: " + cvMessage(e));
  }
  if (image.empty()) throw Error(source, "cannot decode image (corrupt or unsupported variant)");
  return image;
}

Intrinsics kinectDefaults(const IoOptions& io) { return kinectIntrinsics(io); }

Frame decodePair(const std::string& depth_bytes, const std::string& depth_source, const std::string& color_bytes,
                 const std::string& color_source, const SourceOptions& options,
                 const std::optional<Intrinsics>& camera) {
  // The fallback when no intrinsics are given (sourceIntrinsics uses options.intrinsics first).
  const Intrinsics base = options.intrinsics ? *options.intrinsics : camera ? *camera : kinectDefaults(options.io);

  Frame frame;
  frame.source = depth_source;
  frame.depth = depthImageToMetres(decodeBytes(depth_bytes, depth_source), options.io.depth_scale, depth_source);
  frame.depth_intrinsics = sourceIntrinsics(options, base, frame.depth.cols, frame.depth.rows, depth_source);
  if (!color_bytes.empty()) {
    frame.color = colorImageToBgr(decodeBytes(color_bytes, color_source), color_source);
    const long long cw = frame.color.cols, ch = frame.color.rows, dw = frame.depth.cols, dh = frame.depth.rows;
    if (cw * dh != ch * dw)
      throw Error(color_source, "colour image is " + std::to_string(cw) + "x" + std::to_string(ch) +
                                    " but the depth image is " + std::to_string(dw) + "x" + std::to_string(dh) +
                                    ": the aspect ratios differ");
    frame.color_intrinsics = fitIntrinsics(base, frame.color.cols, frame.color.rows, color_source);
    frame.source += " + " + color_source;
  }
  return frame;
}

/// Lists the image files of a folder by key: stem with an optional recognised suffix removed.
struct Listed {
  std::map<std::string, std::string> depth;  // key -> path
  std::map<std::string, std::string> color;  // key -> path
};

void addUnique(std::map<std::string, std::string>& map, const std::string& key, const fs::path& file,
               const std::string& folder, const char* what) {
  const auto [it, inserted] = map.emplace(key, file.string());
  if (!inserted)
    throw Error(folder, std::string("two ") + what + " images for frame '" + key + "': " +
                            fs::path(it->second).filename().string() + " and " + file.filename().string());
}

std::vector<fs::path> imageFiles(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string name = p.filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code ec2;
    if (!fs::is_regular_file(p, ec2)) continue;
    if (isImageExtension(p.extension().string())) files.push_back(p);
  }
  if (ec) throw Error(folder.string(), "cannot list folder: " + ec.message());
  return files;
}

bool isDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

std::string describeUnpaired(const std::map<std::string, std::string>& have,
                             const std::map<std::string, std::string>& other, const char* what, const char* missing) {
  std::size_t count = 0;
  std::string first;
  for (const auto& [key, path] : have)
    if (!other.count(key)) {
      if (count++ == 0) first = fs::path(path).filename().string();
    }
  if (count == 0) return {};
  return std::to_string(count) + " " + what + " image(s) without a " + missing + " partner, first " + first;
}

}  // namespace

// ---- small public helpers ---------------------------------------------------------------------

std::optional<double> stampFromName(const std::string& stem) {
  // "...YYYYMMDDTHHMMSS[.ffffff]..." (UTC)
  for (std::size_t t = 8; t + 7 <= stem.size(); ++t) {
    if (stem[t] != 'T' || !allDigits(stem, t - 8, 8) || !allDigits(stem, t + 1, 6)) continue;
    if (t > 8 && isDigit(stem[t - 9])) continue;           // more than 8 digits before the T
    if (t + 7 < stem.size() && isDigit(stem[t + 7])) continue;  // more than 6 after
    const int year = digitsValue(stem, t - 8, 4), month = digitsValue(stem, t - 4, 2), day = digitsValue(stem, t - 2, 2);
    const int hour = digitsValue(stem, t + 1, 2), minute = digitsValue(stem, t + 3, 2), second = digitsValue(stem, t + 5, 2);
    static const int kDays[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (month < 1 || month > 12 || day < 1 || day > kDays[month - 1] || hour > 23 || minute > 59 || second > 59)
      continue;
    const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    if (month == 2 && day == 29 && !leap) continue;
    double fraction = 0.0;
    std::size_t pos = t + 7;
    if (pos < stem.size() && stem[pos] == '.' && pos + 1 < stem.size() && isDigit(stem[pos + 1])) {
      double scale = 0.1;
      for (++pos; pos < stem.size() && isDigit(stem[pos]); ++pos, scale *= 0.1) fraction += (stem[pos] - '0') * scale;
    }
    const long long days = daysFromCivil(year, static_cast<unsigned>(month), static_cast<unsigned>(day));
    return static_cast<double>(days * 86400LL + hour * 3600LL + minute * 60LL + second) + fraction;
  }
  // Plain decimal seconds with a fractional part: "1305031102.175304".
  const std::size_t dot = stem.find('.');
  if (dot != std::string::npos && dot > 0 && dot + 1 < stem.size() && allDigits(stem, 0, dot) &&
      allDigits(stem, dot + 1, stem.size() - dot - 1) && dot <= 12) {
    const double value = std::strtod(stem.c_str(), nullptr);
    if (std::isfinite(value)) return value;
  }
  return std::nullopt;
}

bool naturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (isDigit(a[i]) && isDigit(b[j])) {
      std::size_t i0 = i, j0 = j;
      while (i0 < a.size() && a[i0] == '0') ++i0;
      while (j0 < b.size() && b[j0] == '0') ++j0;
      std::size_t i1 = i0, j1 = j0;
      while (i1 < a.size() && isDigit(a[i1])) ++i1;
      while (j1 < b.size() && isDigit(b[j1])) ++j1;
      if (i1 - i0 != j1 - j0) return i1 - i0 < j1 - j0;
      const int c = a.compare(i0, i1 - i0, b, j0, j1 - j0);
      if (c != 0) return c < 0;
      i = i1;
      j = j1;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  if ((a.size() - i) != (b.size() - j)) return a.size() - i < b.size() - j;
  return a < b;  // equal up to leading zeros: a fixed tie-break
}

Intrinsics fitIntrinsics(const Intrinsics& k, int width, int height, const std::string& source) {
  k.validate(source);
  if (width <= 0 || height <= 0) throw Error(source, "image has no pixels");
  if (k.width == width && k.height == height) return k;
  if (static_cast<long long>(k.width) * height != static_cast<long long>(k.height) * width)
    throw Error(source, "image is " + std::to_string(width) + "x" + std::to_string(height) + " but the intrinsics are for " +
                            std::to_string(k.width) + "x" + std::to_string(k.height) + " (different aspect ratio)");
  return k.resized(width, height);
}

Intrinsics sourceIntrinsics(const SourceOptions& options, const Intrinsics& fallback, int width, int height,
                            const std::string& source) {
  if (!options.intrinsics) return fitIntrinsics(fallback, width, height, source);
  Intrinsics k = *options.intrinsics;
  if (options.intrinsics_any_size) k.width = width, k.height = height;
  k.validate("intrinsics option");
  return fitIntrinsics(k, width, height, source);
}

std::optional<Intrinsics> findIntrinsics(const std::string& folder, const SourceOptions& options) {
  if (options.intrinsics) {
    options.intrinsics->validate("intrinsics option");
    return options.intrinsics;
  }
  if (!options.intrinsics_file.empty()) return readIntrinsicsYaml(options.intrinsics_file);
  if (!folder.empty()) {
    for (const char* name : {"intrinsics.yaml", "camera.yaml"}) {
      const fs::path file = fs::path(folder) / name;
      std::error_code ec;
      if (fs::is_regular_file(file, ec)) return readIntrinsicsYaml(file.string());
    }
  }
  return std::nullopt;
}

cv::Mat depthImageToMetres(const cv::Mat& image, double depth_scale, const std::string& source) {
  if (image.empty()) throw Error(source, "empty depth image");
  if (image.channels() != 1)
    throw Error(source, "depth image has " + std::to_string(image.channels()) + " channels; expected one (16-bit " +
                            depthUnits(depth_scale) + ")");
  cv::Mat depth(image.rows, image.cols, CV_32FC1);
  switch (image.depth()) {
    case CV_8U:
    case CV_8S:
      throw Error(source, "depth image is 8-bit; expected 16-bit " + depthUnits(depth_scale));
    case CV_16U: {
      if (!(std::isfinite(depth_scale) && depth_scale > 0))
        throw Error("io.depth_scale", "must be a positive finite number of metres per unit");
      for (int r = 0; r < image.rows; ++r) {
        const auto* in = image.ptr<std::uint16_t>(r);
        auto* out = depth.ptr<float>(r);
        for (int c = 0; c < image.cols; ++c)
          out[c] = in[c] == 0 ? kNaN : static_cast<float>(in[c] * depth_scale);
      }
      return depth;
    }
    case CV_32F: {
      float largest = 0.0f;
      for (int r = 0; r < image.rows; ++r) {
        const auto* in = image.ptr<float>(r);
        auto* out = depth.ptr<float>(r);
        for (int c = 0; c < image.cols; ++c) {
          const float v = in[c];
          const bool ok = std::isfinite(v) && v > 0.0f;
          out[c] = ok ? v : kNaN;
          if (ok) largest = std::max(largest, v);
        }
      }
      if (largest > kMaxFloatDepthMetres)
        throw Error(source, "float depth image has values up to " + std::to_string(largest) +
                                "; expected metres (convert other units to 16-bit millimetres)");
      return depth;
    }
    default:
      throw Error(source, "depth image has an unsupported sample type (" +
                              std::string(image.depth() == CV_16S ? "16-bit signed" :
                                          image.depth() == CV_32S ? "32-bit integer" : "64-bit float") +
                              "); expected 16-bit " + depthUnits(depth_scale));
  }
}

cv::Mat colorImageToBgr(const cv::Mat& image, const std::string& source) {
  if (image.empty()) throw Error(source, "empty colour image");
  if (image.depth() != CV_8U)
    throw Error(source, "colour image is not 8-bit (" + std::to_string(image.elemSize1() * 8) + "-bit samples)");
  cv::Mat bgr;
  switch (image.channels()) {
    case 1: cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR); break;
    case 3: bgr = image.clone(); break;
    case 4: cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR); break;
    default:
      throw Error(source, "colour image has " + std::to_string(image.channels()) + " channels; expected 1, 3 or 4");
  }
  return bgr;
}

Frame decodeImagePair(const std::string& depth_bytes, const std::string& color_bytes, const std::string& source,
                      const SourceOptions& options, const std::optional<Intrinsics>& camera) {
  Frame frame = decodePair(depth_bytes, source, color_bytes, source, options, camera);
  frame.source = source;
  frame.index = 0;
  return frame;
}

std::vector<Association> parseAssociations(const std::string& text, const std::string& source) {
  std::vector<Association> out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    const std::string where = "line " + std::to_string(number) + ": ";
    if (f.size() != 4)
      throw Error(source, where + "expected 4 fields 'stamp_rgb rgb_file stamp_depth depth_file', found " +
                              std::to_string(f.size()));
    auto stamp = [&](const std::string& s, const char* what) {
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (end == s.c_str() || *end != '\0' || !std::isfinite(v))
        throw Error(source, where + what + " stamp '" + s + "' is not a finite number");
      return v;
    };
    Association a;
    a.color_stamp = stamp(f[0], "rgb");
    a.color = f[1];
    a.depth_stamp = stamp(f[2], "depth");
    a.depth = f[3];
    a.line = number;
    out.push_back(std::move(a));
  }
  if (out.empty()) throw Error(source, "no image pairs (only comments or blank lines)");
  return out;
}

// ---- ImagePairSource --------------------------------------------------------------------------

ImagePairSource::ImagePairSource(const std::string& path, const SourceOptions& options)
    : path_(path), options_(options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path, "no such folder");
  if (!isDir(path)) throw Error(path, "not a folder (image pairs are read from a folder)");
  camera_ = findIntrinsics(path, options);
  const fs::path root(path);

  if (!options.associations_file.empty()) {
    const std::string& assoc = options.associations_file;
    for (const Association& a : parseAssociations(readFile(assoc), assoc)) {
      auto resolve = [&](const std::string& file) {
        const fs::path p(file);
        const fs::path full = p.is_absolute() ? p : root / p;
        std::error_code ec2;
        if (!fs::is_regular_file(full, ec2))
          throw Error(assoc, "line " + std::to_string(a.line) + ": " + full.string() + " does not exist");
        return full.string();
      };
      pairs_.push_back({resolve(a.depth), resolve(a.color), a.depth_stamp});
    }
    return;
  }

  Listed listed;
  const fs::path depth_dir = root / "depth";
  if (isDir(depth_dir)) {
    // Layout "depth/NNN.ext + rgb|color|colour/NNN.ext".
    std::string color_name;
    for (const char* name : {"rgb", "color", "colour"}) {
      if (!isDir(root / name)) continue;
      if (!color_name.empty())
        throw Error(path, "both " + color_name + "/ and " + name + "/ exist: cannot tell which holds the colour images");
      color_name = name;
    }
    for (const fs::path& f : imageFiles(depth_dir)) addUnique(listed.depth, f.stem().string(), f, path, "depth");
    if (!color_name.empty())
      for (const fs::path& f : imageFiles(root / color_name)) addUnique(listed.color, f.stem().string(), f, path, "colour");
    if (listed.depth.empty()) throw Error(depth_dir.string(), "no depth images (.png, .tif, .tiff)");
    if (!color_name.empty() && listed.color.empty())
      throw Error((root / color_name).string(), "no colour images (.png, .jpg, .tif, .tiff)");
  } else {
    // Layout "<key>_depth.ext + <key>_rgb|_color|_colour.ext" in one folder.
    for (const fs::path& f : imageFiles(root)) {
      const std::string stem = f.stem().string();
      const std::string low = lower(stem);
      auto ends = [&](const std::string& suffix) {
        return low.size() > suffix.size() && low.compare(low.size() - suffix.size(), suffix.size(), suffix) == 0;
      };
      if (ends("_depth")) {
        addUnique(listed.depth, stem.substr(0, stem.size() - 6), f, path, "depth");
      } else {
        for (const std::string suffix : {"_rgb", "_color", "_colour"})
          if (ends(suffix)) {
            addUnique(listed.color, stem.substr(0, stem.size() - suffix.size()), f, path, "colour");
            break;
          }
      }
    }
    if (listed.depth.empty())
      throw Error(path, listed.color.empty()
                            ? "no depth images found (expected depth/ + rgb/ folders, *_depth.* + *_rgb.* files, "
                              "or an associations file)"
                            : "colour images but no *_depth.* images");
  }

  depth_only_ = listed.color.empty();
  if (!depth_only_) {
    std::string problem = describeUnpaired(listed.depth, listed.color, "depth", "colour");
    if (problem.empty()) problem = describeUnpaired(listed.color, listed.depth, "colour", "depth");
    if (!problem.empty()) throw Error(path, problem);
  }

  std::vector<std::pair<std::string, ImagePairFiles>> keyed;
  bool all_stamped = true;
  for (const auto& [key, depth_file] : listed.depth) {
    ImagePairFiles files;
    files.depth = depth_file;
    if (!depth_only_) files.color = listed.color.at(key);
    files.stamp = stampFromName(key);
    all_stamped = all_stamped && files.stamp.has_value();
    keyed.emplace_back(key, files);
  }
  if (all_stamped) {
    std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
      if (*a.second.stamp != *b.second.stamp) return *a.second.stamp < *b.second.stamp;
      return naturalLess(a.first, b.first);
    });
  } else {
    std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return naturalLess(a.first, b.first); });
  }
  for (auto& [key, files] : keyed) {
    if (!all_stamped) files.stamp.reset();
    pairs_.push_back(std::move(files));
  }
}

bool ImagePairSource::next(Frame& frame) {
  if (next_ >= pairs_.size()) return false;
  const std::size_t index = next_++;
  const ImagePairFiles& files = pairs_[index];
  const std::string color_bytes = files.color.empty() ? std::string() : readFile(files.color);
  if (!files.color.empty() && color_bytes.empty()) throw Error(files.color, "empty image file");
  Frame f = decodePair(readFile(files.depth), files.depth, color_bytes, files.color, options_, camera_);
  f.index = static_cast<std::int64_t>(index);
  f.stamp = files.stamp ? *files.stamp : static_cast<double>(index) * options_.io.default_frame_period;
  f.validate();
  frame = std::move(f);
  return true;
}

void ImagePairSource::seek(std::size_t index) {
  if (index > pairs_.size())
    throw Error(path_, "cannot seek to frame " + std::to_string(index) + ": the sequence has " +
                           std::to_string(pairs_.size()) + " frames");
  next_ = index;
}

}  // namespace rgbd_people
