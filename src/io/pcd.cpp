// PCD v0.7 reader and writer (docs/formats-pcd.md). No PCL: the format is parsed here.
#include "rgbd_people/io/pcd.h"
#include "rgbd_people/io/options.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

#include <Eigen/Geometry>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "text_lines.h"

namespace fs = std::filesystem;

namespace rgbd_people {
namespace {

using io_detail::commentText;
using io_detail::shortestFloat;
using io_detail::splitWords;

// Limits that reject absurd headers before anything is allocated.
constexpr std::uint64_t kMaxPoints = std::uint64_t(1) << 28;   // 268 M points
constexpr std::uint64_t kMaxDimension = std::uint64_t(1) << 28;
constexpr std::size_t kMaxFields = 1024;
constexpr int kMaxCount = 1 << 16;
constexpr std::uint64_t kMaxPointStep = std::uint64_t(1) << 20;  // bytes per point
constexpr std::uint64_t kMaxLzfRatio = 88;  // a 3-byte LZF back-reference yields at most 264 bytes

// A token of the file shown in a message: printable, short, quoted.
std::string shown(std::string_view token) { return "'" + printableExcerpt(token, 40) + "'"; }

template <class T>
bool parseInteger(std::string_view s, T& value) {
  if (s.empty()) return false;
  const char* b = s.data();
  if (*b == '+') ++b;
  auto [end, ec] = std::from_chars(b, s.data() + s.size(), value);
  return ec == std::errc() && end == s.data() + s.size();
}

template <class T>
bool parseFloat(std::string_view s, T& value) {
  if (s.empty()) return false;
  const char* b = s.data();
  if (*b == '+') ++b;
  auto [end, ec] = std::from_chars(b, s.data() + s.size(), value);
  // Out-of-range values (1e999) are errors, not silent infinities.
  return ec == std::errc() && end == s.data() + s.size();
}

bool allDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Where each field's values live in the decoded buffer.
struct Layout {
  const unsigned char* base = nullptr;
  bool field_major = false;  // binary_compressed: all values of field 0, then field 1, ...
  std::size_t points = 0;
  std::size_t point_step = 0;
  std::vector<std::size_t> offset;  // byte offset of each field within a point
  std::vector<std::size_t> bytes;   // size * count of each field

  const unsigned char* at(std::size_t field, std::size_t point) const {
    return field_major ? base + offset[field] * points + point * bytes[field]
                       : base + point * point_step + offset[field];
  }
};

float readAsFloat(const unsigned char* p, const PcdField& f) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return v;
  };
  switch (f.type) {
    case 'F':
      if (f.size == 4) return get(float());
      {
        const double d = get(double());
        if (std::isfinite(d) && std::abs(d) > std::numeric_limits<float>::max())
          return d > 0 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
        return static_cast<float>(d);
      }
    case 'U':
      switch (f.size) {
        case 1: return static_cast<float>(get(std::uint8_t()));
        case 2: return static_cast<float>(get(std::uint16_t()));
        case 4: return static_cast<float>(get(std::uint32_t()));
        default: return static_cast<float>(get(std::uint64_t()));
      }
    default:
      switch (f.size) {
        case 1: return static_cast<float>(get(std::int8_t()));
        case 2: return static_cast<float>(get(std::int16_t()));
        case 4: return static_cast<float>(get(std::int32_t()));
        default: return static_cast<float>(get(std::int64_t()));
      }
  }
}

constexpr std::string_view kWriterComment = ".PCD v0.7 - Point Cloud Data file format";

// An integer field's first element (U8 values beyond int64 come back negative: out of range).
std::int64_t readLabel(const unsigned char* p, const PcdField& f) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return v;
  };
  if (f.type == 'U') {
    switch (f.size) {
      case 1: return get(std::uint8_t());
      case 2: return get(std::uint16_t());
      case 4: return get(std::uint32_t());
      default: return static_cast<std::int64_t>(get(std::uint64_t()));
    }
  }
  switch (f.size) {
    case 1: return get(std::int8_t());
    case 2: return get(std::int16_t());
    case 4: return get(std::int32_t());
    default: return get(std::int64_t());
  }
}

struct Header {
  std::vector<std::string> comments;
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 0, points = 0;
  Pose viewpoint = Pose::Identity();
  PcdEncoding encoding = PcdEncoding::Binary;
  std::size_t data_offset = 0;
  std::size_t data_line = 0;  // 1-based line number of the first data line
};

Header parseHeader(std::string_view bytes, const std::string& src) {
  Header h;
  std::vector<std::string_view> names, sizes, types, counts;
  bool have_fields = false, have_size = false, have_type = false, have_count = false, have_width = false,
       have_height = false, have_points = false, have_viewpoint = false, have_version = false, have_data = false;
  std::size_t pos = 0, line_no = 0;
  while (!have_data) {
    if (pos >= bytes.size()) throw Error(src, "not a PCD file: the header has no DATA line");
    std::size_t end = bytes.find('\n', pos);
    const std::size_t next = end == std::string_view::npos ? bytes.size() : end + 1;
    if (end == std::string_view::npos) end = bytes.size();
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = next;
    ++line_no;
    const auto words = splitWords(line);
    if (words.empty()) continue;
    if (words[0][0] == '#') {
      const std::string text = commentText(line.substr(line.find('#') + 1));
      if (text != kWriterComment) h.comments.push_back(text);
      continue;
    }
    const std::string_view key = words[0];
    const std::string where = "header line " + std::to_string(line_no) + " (" + std::string(key.substr(0, 12)) + "): ";
    auto once = [&](bool& seen) {
      if (seen) throw Error(src, where + "appears twice");
      seen = true;
    };
    auto one_number = [&](std::uint64_t& value, const char* what) {
      if (words.size() != 2) throw Error(src, where + "expected one " + what);
      if (!parseInteger(words[1], value)) throw Error(src, where + shown(words[1]) + " is not a non-negative integer");
    };
    auto list = [&](std::vector<std::string_view>& out) {
      if (words.size() < 2) throw Error(src, where + "lists nothing");
      if (words.size() - 1 > kMaxFields) throw Error(src, where + "more than " + std::to_string(kMaxFields) + " fields");
      out.assign(words.begin() + 1, words.end());
    };
    if (key == "VERSION") {
      once(have_version);
      if (words.size() != 2 || (words[1] != "0.7" && words[1] != ".7"))
        throw Error(src, where + "unsupported version " + shown(words.size() > 1 ? words[1] : "") + " (only 0.7)");
    } else if (key == "FIELDS") {
      once(have_fields);
      list(names);
    } else if (key == "SIZE") {
      once(have_size);
      list(sizes);
    } else if (key == "TYPE") {
      once(have_type);
      list(types);
    } else if (key == "COUNT") {
      once(have_count);
      list(counts);
    } else if (key == "WIDTH") {
      once(have_width);
      one_number(h.width, "width");
    } else if (key == "HEIGHT") {
      once(have_height);
      one_number(h.height, "height");
    } else if (key == "POINTS") {
      once(have_points);
      one_number(h.points, "point count");
    } else if (key == "VIEWPOINT") {
      once(have_viewpoint);
      if (words.size() != 8) throw Error(src, where + "expected 7 numbers (tx ty tz qw qx qy qz)");
      double v[7];
      for (int i = 0; i < 7; ++i)
        if (!parseFloat(words[i + 1], v[i]) || !std::isfinite(v[i]))
          throw Error(src, where + shown(words[i + 1]) + " is not a finite number");
      Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
      const double norm = q.norm();
      if (std::abs(norm - 1.0) > 1e-3) throw Error(src, where + "the quaternion is not of unit length (norm " + std::to_string(norm) + ")");
      q.normalize();
      h.viewpoint = Pose::Identity();
      h.viewpoint.linear() = q.toRotationMatrix();
      h.viewpoint.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
      // Keep an exact identity exact (normalisation must not add rounding noise).
      if (v[0] == 0 && v[1] == 0 && v[2] == 0 && v[3] == 1 && v[4] == 0 && v[5] == 0 && v[6] == 0) h.viewpoint = Pose::Identity();
    } else if (key == "DATA") {
      once(have_data);
      if (words.size() != 2) throw Error(src, where + "expected ascii, binary or binary_compressed");
      if (words[1] == "ascii") h.encoding = PcdEncoding::Ascii;
      else if (words[1] == "binary") h.encoding = PcdEncoding::Binary;
      else if (words[1] == "binary_compressed") h.encoding = PcdEncoding::BinaryCompressed;
      else throw Error(src, where + "unknown DATA kind " + shown(words[1]) + " (expected ascii, binary or binary_compressed)");
      h.data_offset = pos;
      h.data_line = line_no + 1;
    } else {
      throw Error(src, "header line " + std::to_string(line_no) + ": unknown keyword " + shown(key));
    }
  }

  auto missing = [&](bool have, const char* key) {
    if (!have) throw Error(src, std::string("the header has no ") + key + " line");
  };
  missing(have_fields, "FIELDS");
  missing(have_size, "SIZE");
  missing(have_type, "TYPE");
  missing(have_width, "WIDTH");
  missing(have_height, "HEIGHT");
  missing(have_points, "POINTS");
  const std::size_t nf = names.size();
  auto same_count = [&](const std::vector<std::string_view>& v, const char* key) {
    if (v.size() != nf)
      throw Error(src, std::string("header lists ") + std::to_string(nf) + " FIELDS but " + std::to_string(v.size()) + " " + key);
  };
  same_count(sizes, "SIZE values");
  same_count(types, "TYPE values");
  if (have_count) same_count(counts, "COUNT values");

  std::uint64_t step = 0;
  for (std::size_t i = 0; i < nf; ++i) {
    PcdField f;
    f.name = std::string(names[i]);
    const std::string field = "field " + shown(names[i]) + ": ";
    if (f.name != "_")
      for (std::size_t j = 0; j < i; ++j)
        if (h.fields[j].name == f.name) throw Error(src, field + "appears twice in FIELDS");
    std::uint64_t size = 0;
    if (!parseInteger(sizes[i], size) || (size != 1 && size != 2 && size != 4 && size != 8))
      throw Error(src, field + "SIZE " + shown(sizes[i]) + " is not 1, 2, 4 or 8");
    f.size = static_cast<int>(size);
    if (types[i].size() != 1 || (types[i][0] != 'F' && types[i][0] != 'U' && types[i][0] != 'I'))
      throw Error(src, field + "TYPE " + shown(types[i]) + " is not F, U or I");
    f.type = types[i][0];
    if (f.type == 'F' && f.size != 4 && f.size != 8) throw Error(src, field + "a float (TYPE F) must have SIZE 4 or 8");
    if (have_count) {
      std::uint64_t count = 0;
      if (!parseInteger(counts[i], count) || count < 1 || count > static_cast<std::uint64_t>(kMaxCount))
        throw Error(src, field + "COUNT " + shown(counts[i]) + " is not between 1 and " + std::to_string(kMaxCount));
      f.count = static_cast<int>(count);
    }
    step += static_cast<std::uint64_t>(f.size) * f.count;
    h.fields.push_back(std::move(f));
  }
  if (step > kMaxPointStep) throw Error(src, "a point of " + std::to_string(step) + " bytes is absurdly large");
  if (h.width < 1 || h.height < 1)
    throw Error(src, "WIDTH " + std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height) + ": the cloud is empty");
  if (h.width > kMaxDimension || h.height > kMaxDimension)
    throw Error(src, "WIDTH " + std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height) + " is absurdly large");
  const std::uint64_t wh = h.width * h.height;  // both < 2^28: no overflow
  if (h.points != wh)
    throw Error(src, "header says POINTS " + std::to_string(h.points) + " but WIDTH x HEIGHT = " + std::to_string(h.width) +
                         " x " + std::to_string(h.height) + " = " + std::to_string(wh));
  if (h.points > kMaxPoints) throw Error(src, std::to_string(h.points) + " points is absurdly many");
  return h;
}

// ASCII data into a point-major buffer of the binary layout.
std::string decodeAscii(std::string_view data, const Header& h, const Layout& layout, const std::string& src) {
  std::size_t values = 0;
  for (const auto& f : h.fields) values += static_cast<std::size_t>(f.count);
  // Every value needs at least one character: reject an impossible POINTS before allocating.
  if (h.points > data.size() / std::max<std::size_t>(values, 1) + 1)
    throw Error(src, "ascii DATA of " + std::to_string(data.size()) + " bytes cannot hold the " + std::to_string(h.points) +
                         " points the header announces");
  std::string buffer(static_cast<std::size_t>(h.points) * layout.point_step, '\0');
  auto* out = reinterpret_cast<unsigned char*>(buffer.data());
  std::size_t pos = 0, line_no = h.data_line - 1, point = 0;
  while (pos < data.size()) {
    std::size_t end = data.find('\n', pos);
    if (end == std::string_view::npos) end = data.size();
    const std::string_view line = data.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const auto words = splitWords(line);
    if (words.empty()) continue;
    const std::string where = "ascii line " + std::to_string(line_no) + ": ";
    if (point >= h.points) throw Error(src, where + "more data lines than the " + std::to_string(h.points) + " POINTS of the header");
    if (words.size() != values)
      throw Error(src, where + std::to_string(words.size()) + " values but the header needs " + std::to_string(values));
    std::size_t w = 0;
    unsigned char* p = out + point * layout.point_step;
    for (std::size_t fi = 0; fi < h.fields.size(); ++fi) {
      const PcdField& f = h.fields[fi];
      const bool packed_colour = f.type == 'F' && f.size == 4 && (f.name == "rgb" || f.name == "rgba");
      for (int c = 0; c < f.count; ++c, ++w) {
        const std::string_view t = words[w];
        unsigned char* dst = p + layout.offset[fi] + static_cast<std::size_t>(c) * f.size;
        auto bad = [&]() {
          return Error(src, where + shown(t) + " is not a valid " + std::string(1, f.type) + std::to_string(f.size) +
                                " value (field " + shown(f.name) + ")");
        };
        if (packed_colour && allDigits(t)) {
          // PCL writes the float-packed colour as the integer of its bits.
          std::uint32_t bits = 0;
          if (!parseInteger(t, bits)) throw bad();
          std::memcpy(dst, &bits, 4);
        } else if (f.type == 'F') {
          if (f.size == 4) {
            float v = 0;
            if (!parseFloat(t, v)) throw bad();
            std::memcpy(dst, &v, 4);
          } else {
            double v = 0;
            if (!parseFloat(t, v)) throw bad();
            std::memcpy(dst, &v, 8);
          }
        } else if (f.type == 'U') {
          std::uint64_t v = 0;
          if (!parseInteger(t, v) || (f.size < 8 && v >> (8 * f.size)) != 0) throw bad();
          // Little-endian: the low f.size bytes.
          for (int b = 0; b < f.size; ++b) dst[b] = static_cast<unsigned char>(v >> (8 * b));
        } else {
          std::int64_t v = 0;
          if (!parseInteger(t, v)) throw bad();
          if (f.size < 8) {
            const std::int64_t lim = std::int64_t(1) << (8 * f.size - 1);
            if (v < -lim || v >= lim) throw bad();
          }
          const auto u = static_cast<std::uint64_t>(v);
          for (int b = 0; b < f.size; ++b) dst[b] = static_cast<unsigned char>(u >> (8 * b));
        }
      }
    }
    ++point;
  }
  if (point != h.points)
    throw Error(src, "truncated: ascii DATA holds " + std::to_string(point) + " points but the header says " + std::to_string(h.points));
  return buffer;
}

std::uint32_t readU32(const char* p) {
  std::uint32_t v = 0;
  for (int b = 3; b >= 0; --b) v = (v << 8) | static_cast<unsigned char>(p[b]);
  return v;
}

void appendU32(std::string& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xff));
}

std::string baseName(const std::string& path) { return fs::path(path).filename().string(); }

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
std::int64_t daysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

std::string formatDouble(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  return std::string(buf, end);
}

}  // namespace

const char* pcdEncodingName(PcdEncoding encoding) {
  switch (encoding) {
    case PcdEncoding::Ascii: return "ascii";
    case PcdEncoding::Binary: return "binary";
    case PcdEncoding::BinaryCompressed: return "binary_compressed";
  }
  return "?";
}

PcdCloud parsePcd(std::string_view bytes, const std::string& source) {
  PcdCloud cloud;
  std::string scratch;
  parsePcdInto(bytes, source, cloud, scratch);
  return cloud;
}

void parsePcdInto(std::string_view bytes, const std::string& source, PcdCloud& cloud, std::string& buffer) {
  const std::string& src = source;
  const Header h = parseHeader(bytes, src);

  Layout layout;
  layout.points = static_cast<std::size_t>(h.points);
  for (const auto& f : h.fields) {
    layout.offset.push_back(layout.point_step);
    layout.bytes.push_back(static_cast<std::size_t>(f.size) * f.count);
    layout.point_step += layout.bytes.back();
  }
  auto find = [&](const char* name) -> int {
    for (std::size_t i = 0; i < h.fields.size(); ++i)
      if (h.fields[i].name == name) return static_cast<int>(i);
    return -1;
  };
  const int fx = find("x"), fy = find("y"), fz = find("z");
  if (fx < 0 || fy < 0 || fz < 0) {
    std::string which;
    for (const char* n : {"x", "y", "z"})
      if (find(n) < 0) which += std::string(which.empty() ? "" : ", ") + n;
    throw Error(src, "the cloud has no " + which + " field (FIELDS must include x y z)");
  }
  const int fl = find("label");
  if (fl >= 0 && h.fields[static_cast<std::size_t>(fl)].type == 'F')
    throw Error(src, "field 'label' must be an integer (TYPE U or I), not F");
  int fc = find("rgba");
  if (fc < 0) fc = find("rgb");
  if (fc >= 0 && h.fields[static_cast<std::size_t>(fc)].size != 4)
    throw Error(src, "colour field " + shown(h.fields[static_cast<std::size_t>(fc)].name) + " must have SIZE 4 (packed 0xAARRGGBB)");

  const std::string_view data = bytes.substr(h.data_offset);
  const std::uint64_t total = h.points * layout.point_step;  // <= 2^28 * 2^20: no overflow
  switch (h.encoding) {
    case PcdEncoding::Ascii:
      buffer = decodeAscii(data, h, layout, src);
      layout.base = reinterpret_cast<const unsigned char*>(buffer.data());
      break;
    case PcdEncoding::Binary:
      if (data.size() < total)
        throw Error(src, "truncated: header says " + std::to_string(h.points) + " points of " + std::to_string(layout.point_step) +
                             " bytes (" + std::to_string(total) + " bytes) but binary DATA holds " + std::to_string(data.size()) + " bytes");
      layout.base = reinterpret_cast<const unsigned char*>(data.data());
      break;
    case PcdEncoding::BinaryCompressed: {
      if (data.size() < 8)
        throw Error(src, "truncated: binary_compressed DATA holds " + std::to_string(data.size()) +
                             " bytes, less than its 8-byte size header");
      const std::uint64_t compressed = readU32(data.data());
      const std::uint64_t uncompressed = readU32(data.data() + 4);
      if (uncompressed != total)
        throw Error(src, "binary_compressed DATA announces " + std::to_string(uncompressed) + " uncompressed bytes but " +
                             std::to_string(h.points) + " points of " + std::to_string(layout.point_step) + " bytes need " +
                             std::to_string(total));
      if (compressed > data.size() - 8)
        throw Error(src, "truncated: binary_compressed DATA announces " + std::to_string(compressed) + " compressed bytes but holds " +
                             std::to_string(data.size() - 8));
      if (total > compressed * kMaxLzfRatio)
        throw Error(src, "binary_compressed DATA: " + std::to_string(compressed) + " compressed bytes cannot expand to " +
                             std::to_string(total) + " (LZF expands at most " + std::to_string(kMaxLzfRatio) + "x)");
      lzfDecompressInto(data.substr(8, static_cast<std::size_t>(compressed)), static_cast<std::size_t>(total), src, buffer);
      layout.base = reinterpret_cast<const unsigned char*>(buffer.data());
      layout.field_major = true;
      break;
    }
  }

  cloud.source = source;
  cloud.fields = h.fields;
  cloud.width = static_cast<int>(h.width);
  cloud.height = static_cast<int>(h.height);
  cloud.viewpoint = h.viewpoint;
  cloud.encoding = h.encoding;
  const std::size_t n = layout.points;
  const PcdField &Fx = h.fields[static_cast<std::size_t>(fx)], &Fy = h.fields[static_cast<std::size_t>(fy)],
                 &Fz = h.fields[static_cast<std::size_t>(fz)];
  cloud.cloud.xyz.resize(n);
  const auto isF4 = [](const PcdField& f) { return f.type == 'F' && f.size == 4; };
  if (isF4(Fx) && isF4(Fy) && isF4(Fz)) {  // the common case (every Kinect/PCL file): plain float copies
    const unsigned char *px = layout.at(static_cast<std::size_t>(fx), 0), *py = layout.at(static_cast<std::size_t>(fy), 0),
                        *pz = layout.at(static_cast<std::size_t>(fz), 0);
    const std::size_t step = layout.field_major ? sizeof(float) * static_cast<std::size_t>(Fx.count) : layout.point_step;
    const std::size_t step_y = layout.field_major ? sizeof(float) * static_cast<std::size_t>(Fy.count) : layout.point_step;
    const std::size_t step_z = layout.field_major ? sizeof(float) * static_cast<std::size_t>(Fz.count) : layout.point_step;
    for (std::size_t i = 0; i < n; ++i) {
      float* q = cloud.cloud.xyz[i].data();
      std::memcpy(q, px + i * step, sizeof(float));
      std::memcpy(q + 1, py + i * step_y, sizeof(float));
      std::memcpy(q + 2, pz + i * step_z, sizeof(float));
    }
  } else {
    for (std::size_t i = 0; i < n; ++i)
      cloud.cloud.xyz[i] = Eigen::Vector3f(readAsFloat(layout.at(static_cast<std::size_t>(fx), i), Fx),
                                           readAsFloat(layout.at(static_cast<std::size_t>(fy), i), Fy),
                                           readAsFloat(layout.at(static_cast<std::size_t>(fz), i), Fz));
  }
  if (fc >= 0) {
    cloud.cloud.bgr.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned char* p = layout.at(static_cast<std::size_t>(fc), i);  // little-endian 0xAARRGGBB: B G R A
      cloud.cloud.bgr[i] = cv::Vec3b(p[0], p[1], p[2]);
    }
  }
  if (fc < 0) cloud.cloud.bgr.clear();
  cloud.cloud.label.clear();
  if (fl >= 0) {
    const PcdField& Fl = h.fields[static_cast<std::size_t>(fl)];
    cloud.cloud.label.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t v = readLabel(layout.at(static_cast<std::size_t>(fl), i), Fl);
      if (v < 0 || v > std::int64_t(std::numeric_limits<std::uint32_t>::max()))
        throw Error(src, "point " + std::to_string(i) + ": label " + std::to_string(v) + " is outside [0, 2^32)");
      cloud.cloud.label[i] = static_cast<std::uint32_t>(v);
    }
  }
  cloud.comments = h.comments;
}

PcdCloud readPcdFile(const std::string& path) { return parsePcd(readFile(path), path); }

std::optional<double> pcdStampFromName(const std::string& path) {
  const std::string name = baseName(path);
  auto digits = [&](std::size_t at, std::size_t count, unsigned& value) {
    if (at + count > name.size()) return false;
    value = 0;
    for (std::size_t i = at; i < at + count; ++i) {
      if (name[i] < '0' || name[i] > '9') return false;
      value = value * 10 + static_cast<unsigned>(name[i] - '0');
    }
    return true;
  };
  for (std::size_t i = 0; i + 15 <= name.size(); ++i) {
    if (i > 0 && name[i - 1] >= '0' && name[i - 1] <= '9') continue;  // the date must start a digit run
    unsigned y, mo, d, hh, mi, ss;
    if (!digits(i, 4, y) || !digits(i + 4, 2, mo) || !digits(i + 6, 2, d) || name[i + 8] != 'T' || !digits(i + 9, 2, hh) ||
        !digits(i + 11, 2, mi) || !digits(i + 13, 2, ss))
      continue;
    static constexpr unsigned kDays[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    if (y < 1970 || mo < 1 || mo > 12 || d < 1 || d > kDays[mo - 1] || (mo == 2 && d == 29 && !leap) || hh > 23 || mi > 59 || ss > 59) continue;
    // Seconds and fraction as one decimal number, so that the result is correctly rounded.
    const std::int64_t seconds = daysFromCivil(y, mo, d) * 86400 + hh * 3600 + mi * 60 + ss;
    std::string text = std::to_string(seconds);
    std::size_t j = i + 15;
    if (j + 1 < name.size() && name[j] == '.' && name[j + 1] >= '0' && name[j + 1] <= '9') {
      text += '.';
      for (++j; j < name.size() && name[j] >= '0' && name[j] <= '9' && text.size() < 40; ++j) text += name[j];
    }
    double stamp = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), stamp);
    return stamp;
  }
  return std::nullopt;
}

Frame pcdToFrame(const PcdCloud& cloud) { return pcdToFrame(cloud, SourceOptions()); }

Frame pcdToFrame(const PcdCloud& cloud, const SourceOptions& options, std::int64_t index) {
  Frame frame;
  pcdToFrameInto(cloud, options, index, frame);
  return frame;
}

void pcdToFrameInto(const PcdCloud& cloud, const SourceOptions& options, std::int64_t index, Frame& out) {
  const std::string& src = cloud.source;
  if (!cloud.organized())
    throw Error(src, "unorganized cloud (WIDTH " + std::to_string(cloud.width) + ", HEIGHT " + std::to_string(cloud.height) +
                         "): a frame needs an organized cloud (HEIGHT > 1)");
  if (static_cast<std::size_t>(cloud.width) * static_cast<std::size_t>(cloud.height) != cloud.cloud.xyz.size() ||
      (!cloud.cloud.bgr.empty() && cloud.cloud.bgr.size() != cloud.cloud.xyz.size()))
    throw Error(src, "cloud size does not match WIDTH x HEIGHT");
  if (cloud.width > std::numeric_limits<int>::max() / cloud.height) throw Error(src, "cloud too large for an image");

  // Reuse the caller's image buffers when nobody else holds them (no page faults per frame on a
  // stream); a buffer shared with an earlier frame the caller kept is never written into.
  Frame frame;
  for (auto [from, to] : {std::pair{&out.points, &frame.points}, {&out.depth, &frame.depth}, {&out.color, &frame.color}})
    if (from->u && from->u->refcount == 1) *to = *from;
  out = Frame();
  frame.index = index;
  frame.source = src;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  frame.points.create(cloud.height, cloud.width, CV_32FC3);
  frame.depth.create(cloud.height, cloud.width, CV_32FC1);
  std::size_t valid = 0;
  for (int v = 0; v < cloud.height; ++v) {
    auto* prow = frame.points.ptr<cv::Vec3f>(v);
    auto* drow = frame.depth.ptr<float>(v);
    for (int u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p = cloud.cloud.xyz[static_cast<std::size_t>(v) * cloud.width + u];
      if (std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z())) {
        prow[u] = cv::Vec3f(p.x(), p.y(), p.z());
        drow[u] = p.z() > 0.f ? p.z() : nan;
        if (p.z() > 0.f) ++valid;
      } else {
        prow[u] = cv::Vec3f(nan, nan, nan);
        drow[u] = nan;
      }
    }
  }
  if (cloud.hasColor()) {
    frame.color.create(cloud.height, cloud.width, CV_8UC3);
    for (int v = 0; v < cloud.height; ++v) {
      auto* row = frame.color.ptr<cv::Vec3b>(v);
      for (int u = 0; u < cloud.width; ++u) row[u] = cloud.cloud.bgr[static_cast<std::size_t>(v) * cloud.width + u];
    }
  }

  Intrinsics k;
  if (options.intrinsics) {
    k = *options.intrinsics;
    if (options.intrinsics_any_size) k.width = cloud.width, k.height = cloud.height;
    k.validate(src);
    if (k.width != cloud.width || k.height != cloud.height) k = k.resized(cloud.width, cloud.height);
  } else {
    bool estimated = false;
    if (valid >= 100) {
      try {
        k = estimateIntrinsicsFromPoints(frame.points, src);
        estimated = k.valid();
      } catch (const Error&) {
        estimated = false;
      }
    }
    if (!estimated) {
      k = kinectIntrinsics(options.io).resized(cloud.width, cloud.height);
    }
  }
  frame.depth_intrinsics = k;
  frame.color_intrinsics = k;

  // VIEWPOINT is not a world pose (PCL's 2012 grabber wrote a display flip there): it stays in
  // PcdCloud::viewpoint and never becomes frame.sensor_pose (docs/formats-pcd.md).
  if (auto stamp = pcdStampFromName(src)) frame.stamp = *stamp;
  else frame.stamp = static_cast<double>(index) * options.io.default_frame_period;
  out = std::move(frame);
}

PcdCloud frameToPcd(const Frame& frame) {
  const std::string src = frame.source.empty() ? std::string("frame") : frame.source;
  cv::Mat points;
  if (!frame.points.empty()) {
    if (frame.points.type() != CV_32FC3) throw Error(src, "frame points must be CV_32FC3 to be written as PCD");
    points = frame.points;
  } else if (!frame.depth.empty()) {
    if (frame.depth.type() != CV_32FC1) throw Error(src, "frame depth must be CV_32FC1 to be written as PCD");
    frame.depth_intrinsics.validate(src);
    points = depthToPoints(frame.depth, frame.depth_intrinsics);
  } else {
    throw Error(src, "the frame has neither points nor depth to write as PCD");
  }
  if (!frame.color.empty()) {
    if (frame.color.type() != CV_8UC3) throw Error(src, "frame colour must be CV_8UC3 (BGR) to be written as PCD");
    if (frame.color.size() != points.size())
      throw Error(src, "colour " + std::to_string(frame.color.cols) + "x" + std::to_string(frame.color.rows) +
                           " does not match the cloud " + std::to_string(points.cols) + "x" + std::to_string(points.rows) +
                           " (resize it before writing a PCD)");
  }
  PcdCloud cloud;
  cloud.source = src;
  cloud.width = points.cols;
  cloud.height = points.rows;
  cloud.fields = {{"x", 4, 'F', 1}, {"y", 4, 'F', 1}, {"z", 4, 'F', 1}};
  if (!frame.color.empty()) cloud.fields.push_back({"rgba", 4, 'U', 1});
  cloud.cloud.xyz.reserve(points.total());
  for (int v = 0; v < points.rows; ++v) {
    const auto* row = points.ptr<cv::Vec3f>(v);
    for (int u = 0; u < points.cols; ++u) cloud.cloud.xyz.emplace_back(row[u][0], row[u][1], row[u][2]);
  }
  if (!frame.color.empty()) {
    cloud.cloud.bgr.reserve(points.total());
    for (int v = 0; v < frame.color.rows; ++v) {
      const auto* row = frame.color.ptr<cv::Vec3b>(v);
      for (int u = 0; u < frame.color.cols; ++u) cloud.cloud.bgr.push_back(row[u]);
    }
  }
  return cloud;
}

std::string encodePcd(const PcdCloud& cloud, PcdEncoding encoding) {
  const std::string& src = cloud.source;
  const std::size_t n = cloud.cloud.xyz.size();
  if (cloud.width < 1 || cloud.height < 1 || static_cast<std::size_t>(cloud.width) * static_cast<std::size_t>(cloud.height) != n)
    throw Error(src, "cannot write a PCD: " + std::to_string(n) + " points do not fill WIDTH " + std::to_string(cloud.width) +
                         " x HEIGHT " + std::to_string(cloud.height));
  const bool colour = !cloud.cloud.bgr.empty();
  if (colour && cloud.cloud.bgr.size() != n) throw Error(src, "cannot write a PCD: colour and point counts differ");
  const bool label = !cloud.cloud.label.empty();
  if (label && cloud.cloud.label.size() != n) throw Error(src, "cannot write a PCD: label and point counts differ");

  std::ostringstream head;
  head << "# " << kWriterComment << "\n";
  for (const std::string& c : cloud.comments) {
    if (c.find_first_of("\r\n") != std::string::npos) throw Error(src, "cannot write a PCD: a comment holds a line break");
    head << "# " << c << "\n";
  }
  head << "VERSION 0.7\n";
  head << "FIELDS x y z" << (colour ? " rgba" : "") << (label ? " label" : "") << "\nSIZE 4 4 4" << (colour ? " 4" : "")
       << (label ? " 4" : "") << "\nTYPE F F F" << (colour ? " U" : "") << (label ? " U" : "") << "\nCOUNT 1 1 1"
       << (colour ? " 1" : "") << (label ? " 1" : "") << "\n";
  const std::size_t step = 12 + (colour ? 4 : 0) + (label ? 4 : 0);
  head << "WIDTH " << cloud.width << "\nHEIGHT " << cloud.height << "\n";
  const Eigen::Vector3d t = cloud.viewpoint.translation();
  Eigen::Quaterniond q(cloud.viewpoint.rotation());
  if (cloud.viewpoint.matrix().isIdentity(0.0)) q = Eigen::Quaterniond::Identity();
  head << "VIEWPOINT " << formatDouble(t.x()) << ' ' << formatDouble(t.y()) << ' ' << formatDouble(t.z()) << ' ' << formatDouble(q.w())
       << ' ' << formatDouble(q.x()) << ' ' << formatDouble(q.y()) << ' ' << formatDouble(q.z()) << "\n";
  head << "POINTS " << n << "\nDATA " << pcdEncodingName(encoding) << "\n";
  std::string out = head.str();

  auto rgba = [&](std::size_t i) {
    const cv::Vec3b& c = cloud.cloud.bgr[i];
    return (std::uint32_t(255) << 24) | (std::uint32_t(c[2]) << 16) | (std::uint32_t(c[1]) << 8) | std::uint32_t(c[0]);
  };
  auto append_float = [](std::string& s, float v) {
    char b[4];
    std::memcpy(b, &v, 4);
    s.append(b, 4);
  };
  switch (encoding) {
    case PcdEncoding::Ascii:
      for (std::size_t i = 0; i < n; ++i) {
        const auto& p = cloud.cloud.xyz[i];
        out += shortestFloat(p.x()) + ' ' + shortestFloat(p.y()) + ' ' + shortestFloat(p.z());
        if (colour) out += ' ' + std::to_string(rgba(i));
        if (label) out += ' ' + std::to_string(cloud.cloud.label[i]);
        out += '\n';
      }
      break;
    case PcdEncoding::Binary:
      out.reserve(out.size() + n * step);
      for (std::size_t i = 0; i < n; ++i) {
        const auto& p = cloud.cloud.xyz[i];
        append_float(out, p.x());
        append_float(out, p.y());
        append_float(out, p.z());
        if (colour) appendU32(out, rgba(i));
        if (label) appendU32(out, cloud.cloud.label[i]);
      }
      break;
    case PcdEncoding::BinaryCompressed: {
      std::string soa;
      soa.reserve(n * step);
      for (int c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < n; ++i) append_float(soa, cloud.cloud.xyz[i][c]);
      if (colour)
        for (std::size_t i = 0; i < n; ++i) appendU32(soa, rgba(i));
      if (label)
        for (std::size_t i = 0; i < n; ++i) appendU32(soa, cloud.cloud.label[i]);
      const std::string packed = lzfCompress(soa);
      if (soa.size() > std::numeric_limits<std::uint32_t>::max() || packed.size() > std::numeric_limits<std::uint32_t>::max())
        throw Error(src, "cloud too large for binary_compressed (over 4 GiB)");
      appendU32(out, static_cast<std::uint32_t>(packed.size()));
      appendU32(out, static_cast<std::uint32_t>(soa.size()));
      out += packed;
      break;
    }
  }
  return out;
}

void writePcd(const std::string& path, const PcdCloud& cloud, PcdEncoding encoding) {
  PcdCloud named = cloud;
  if (named.source.empty()) named.source = path;
  writeFileAtomic(path, encodePcd(named, encoding));
}

void writePcd(const std::string& path, const Frame& frame, PcdEncoding encoding) {
  PcdCloud cloud = frameToPcd(frame);
  cloud.source = path;
  writeFileAtomic(path, encodePcd(cloud, encoding));
}

// ---- PcdSource ---------------------------------------------------------------------------------

PcdSource::PcdSource(const std::string& path) : PcdSource(path, SourceOptions()) {}
PcdSource::~PcdSource() = default;

PcdSource::PcdSource(const std::string& path, const SourceOptions& options)
    : path_(path), options_(std::make_unique<SourceOptions>(options)) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw Error(path, "no such file or folder");
  if (fs::is_directory(st)) {
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      if (!entry.is_regular_file(ec)) continue;
      std::string ext = entry.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (ext == ".pcd") files_.push_back(entry.path().string());
    }
    if (ec) throw Error(path, "cannot list the folder: " + ec.message());
    std::sort(files_.begin(), files_.end(),
              [](const std::string& a, const std::string& b) { return fs::path(a).filename() < fs::path(b).filename(); });
    if (files_.empty()) throw Error(path, "the folder holds no .pcd file");
  } else {
    files_.push_back(path);
  }
}

bool PcdSource::next(Frame& frame) {
  if (position_ >= files_.size()) return false;
  const std::size_t i = position_++;  // a bad file is skipped by the next call
  // The file, decompression and cloud buffers are kept between frames.
  readFileInto(files_[i], file_buffer_);
  parsePcdInto(file_buffer_, files_[i], cloud_, data_buffer_);
  pcdToFrameInto(cloud_, *options_, static_cast<std::int64_t>(i), frame);
  return true;
}

void PcdSource::seek(std::size_t index) {
  if (index >= files_.size())
    throw Error(path_, "cannot seek to frame " + std::to_string(index) + ": the source has " + std::to_string(files_.size()) + " frames");
  position_ = index;
}

}  // namespace rgbd_people
