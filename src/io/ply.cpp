// PLY 1.0 point-cloud reader and writer (include/rgbd_people/io/ply.h, docs/formats-pcd.md "PLY").
#include "rgbd_people/io/ply.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "text_lines.h"

namespace rgbd_people {
namespace {

using io_detail::commentText;
using io_detail::shortestFloat;
using io_detail::splitWords;

constexpr std::uint64_t kMaxItems = std::uint64_t(1) << 28;  // per element
constexpr std::size_t kMaxProperties = 1024;
constexpr std::uint64_t kMaxListLength = 1 << 16;

std::string shown(std::string_view token) { return "'" + printableExcerpt(token, 40) + "'"; }

// A scalar type of PLY: its size and whether it is a float / signed.
struct Type {
  int size = 0;
  bool is_float = false, is_signed = false;
};

bool typeOf(std::string_view name, Type& t) {
  static const std::pair<const char*, Type> kTypes[] = {
      {"char", {1, false, true}},    {"int8", {1, false, true}},     {"uchar", {1, false, false}},
      {"uint8", {1, false, false}},  {"short", {2, false, true}},    {"int16", {2, false, true}},
      {"ushort", {2, false, false}}, {"uint16", {2, false, false}}, {"int", {4, false, true}},
      {"int32", {4, false, true}},   {"uint", {4, false, false}},   {"uint32", {4, false, false}},
      {"float", {4, true, true}},    {"float32", {4, true, true}},  {"double", {8, true, true}},
      {"float64", {8, true, true}}};
  for (const auto& [n, type] : kTypes)
    if (name == n) return t = type, true;
  return false;
}

struct Property {
  std::string name;
  Type type;
  bool list = false;
  Type count_type;  // for lists
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::vector<std::string> comments;
  std::vector<Element> elements;
  std::size_t data_offset = 0;
};

Header parseHeader(std::string_view bytes, const std::string& src) {
  Header h;
  std::size_t pos = 0, line_no = 0;
  bool have_format = false, done = false;
  while (!done) {
    if (pos >= bytes.size()) throw Error(src, "not a PLY file: the header has no end_header line");
    std::size_t end = bytes.find('\n', pos);
    const std::size_t next = end == std::string_view::npos ? bytes.size() : end + 1;
    if (end == std::string_view::npos) end = bytes.size();
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = next;
    ++line_no;
    const auto words = splitWords(line);
    if (line_no == 1) {
      if (words.size() != 1 || words[0] != "ply") throw Error(src, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (words.empty()) continue;
    const std::string_view key = words[0];
    const std::string where = "header line " + std::to_string(line_no) + " (" + std::string(key.substr(0, 12)) + "): ";
    if (key == "comment") {
      h.comments.push_back(commentText(line.substr(line.find("comment") + 7)));
    } else if (key == "obj_info") {
      continue;
    } else if (key == "format") {
      if (have_format) throw Error(src, where + "appears twice");
      have_format = true;
      if (words.size() != 3) throw Error(src, where + "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (words[1] == "ascii") h.encoding = PlyEncoding::Ascii;
      else if (words[1] == "binary_little_endian") h.encoding = PlyEncoding::BinaryLittleEndian;
      else if (words[1] == "binary_big_endian") h.encoding = PlyEncoding::BinaryBigEndian;
      else throw Error(src, where + "unknown format " + shown(words[1]));
      if (words[2] != "1.0" && words[2] != "1") throw Error(src, where + "unsupported version " + shown(words[2]) + " (only 1.0)");
    } else if (key == "element") {
      if (words.size() != 3) throw Error(src, where + "expected 'element <name> <count>'");
      Element e;
      e.name = std::string(words[1]);
      auto [p, ec] = std::from_chars(words[2].data(), words[2].data() + words[2].size(), e.count);
      if (ec != std::errc() || p != words[2].data() + words[2].size())
        throw Error(src, where + shown(words[2]) + " is not a non-negative integer");
      if (e.count > kMaxItems) throw Error(src, where + "more than 2^28 items");
      for (const Element& o : h.elements)
        if (o.name == e.name) throw Error(src, where + "element " + shown(e.name) + " appears twice");
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) throw Error(src, where + "a property before any element");
      Element& e = h.elements.back();
      if (e.properties.size() >= kMaxProperties) throw Error(src, where + "more than 1024 properties");
      Property p;
      if (words.size() == 5 && words[1] == "list") {
        p.list = true;
        if (!typeOf(words[2], p.count_type) || p.count_type.is_float)
          throw Error(src, where + "list count type " + shown(words[2]) + " is not an integer type");
        if (!typeOf(words[3], p.type)) throw Error(src, where + "unknown type " + shown(words[3]));
        p.name = std::string(words[4]);
      } else if (words.size() == 3) {
        if (!typeOf(words[1], p.type)) throw Error(src, where + "unknown type " + shown(words[1]));
        p.name = std::string(words[2]);
      } else {
        throw Error(src, where + "expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      for (const Property& o : e.properties)
        if (o.name == p.name) throw Error(src, where + "property " + shown(p.name) + " appears twice");
      e.properties.push_back(std::move(p));
    } else if (key == "end_header") {
      done = true;
    } else {
      throw Error(src, where + "unknown keyword " + shown(key));
    }
  }
  if (!have_format) throw Error(src, "the header has no format line");
  h.data_offset = pos;
  return h;
}

// Reads the values of the body one at a time, ascii or binary.
class Reader {
 public:
  Reader(std::string_view data, PlyEncoding encoding, const std::string& src) : data_(data), enc_(encoding), src_(src) {}

  // The next value of `type`; `what` names it in errors.
  double next(const Type& t, const std::string& what) {
    if (enc_ == PlyEncoding::Ascii) return nextAscii(t, what);
    if (pos_ + std::size_t(t.size) > data_.size())
      throw Error(src_, "truncated: the binary data end in " + what + " (" + std::to_string(data_.size()) + " bytes)");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, std::size_t(t.size));
    pos_ += std::size_t(t.size);
    if (enc_ == PlyEncoding::BinaryBigEndian)
      for (int i = 0; i < t.size / 2; ++i) std::swap(b[i], b[t.size - 1 - i]);
    auto get = [&b](auto v) {
      std::memcpy(&v, b, sizeof v);
      return static_cast<double>(v);
    };
    if (t.is_float) return t.size == 4 ? get(float()) : get(double());
    switch (t.size) {
      case 1: return t.is_signed ? get(std::int8_t()) : get(std::uint8_t());
      case 2: return t.is_signed ? get(std::int16_t()) : get(std::uint16_t());
      default: return t.is_signed ? get(std::int32_t()) : get(std::uint32_t());
    }
  }

 private:
  double nextAscii(const Type& t, const std::string& what) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    if (pos_ >= data_.size()) throw Error(src_, "truncated: the ascii data end in " + what);
    std::size_t end = pos_;
    while (end < data_.size() && !std::isspace(static_cast<unsigned char>(data_[end]))) ++end;
    const std::string_view token = data_.substr(pos_, end - pos_);
    pos_ = end;
    const char* b = token.data() + (token[0] == '+' ? 1 : 0);
    const char* e = token.data() + token.size();
    if (t.is_float) {
      double v = 0;
      auto [p, ec] = std::from_chars(b, e, v);
      if (ec == std::errc() && p == e) return v;
      if (token == "nan" || token == "NaN") return std::numeric_limits<double>::quiet_NaN();
      throw Error(src_, what + ": " + shown(token) + " is not a finite number");
    }
    std::int64_t v = 0;
    auto [p, ec] = std::from_chars(b, e, v);
    const double lo = t.is_signed ? -std::ldexp(1.0, 8 * t.size - 1) : 0.0;
    const double hi = t.is_signed ? std::ldexp(1.0, 8 * t.size - 1) - 1 : std::ldexp(1.0, 8 * t.size) - 1;
    if (ec != std::errc() || p != e || double(v) < lo || double(v) > hi)
      throw Error(src_, what + ": " + shown(token) + " is not an integer of its type's range");
    return static_cast<double>(v);
  }

  std::string_view data_;
  PlyEncoding enc_;
  const std::string& src_;
  std::size_t pos_ = 0;
};

template <class T>
void appendBinary(std::string& out, T v, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(b, sizeof(T));
}

}  // namespace

const char* plyEncodingName(PlyEncoding encoding) {
  switch (encoding) {
    case PlyEncoding::Ascii: return "ascii";
    case PlyEncoding::BinaryLittleEndian: return "binary_little_endian";
    case PlyEncoding::BinaryBigEndian: return "binary_big_endian";
  }
  return "?";
}

PlyCloud parsePly(std::string_view bytes, const std::string& source) {
  const std::string& src = source;
  const Header h = parseHeader(bytes, src);
  PlyCloud out;
  out.source = source;
  out.encoding = h.encoding;
  out.comments = h.comments;
  const Element* vertex = nullptr;
  for (const Element& e : h.elements)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) throw Error(src, "the header has no vertex element");
  int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1, il = -1;
  for (std::size_t i = 0; i < vertex->properties.size(); ++i) {
    const Property& p = vertex->properties[i];
    int* slot = p.name == "x" ? &ix : p.name == "y" ? &iy : p.name == "z" ? &iz : p.name == "red" ? &ir
              : p.name == "green" ? &ig : p.name == "blue" ? &ib : p.name == "label" ? &il : nullptr;
    if (!slot) continue;
    if (p.list) throw Error(src, "vertex property " + shown(p.name) + " must be a scalar, not a list");
    if (slot != &ix && slot != &iy && slot != &iz && p.type.is_float)
      throw Error(src, "vertex property " + shown(p.name) + " must be an integer type");
    *slot = int(i);
  }
  if (ix < 0 || iy < 0 || iz < 0) throw Error(src, "the vertex element has no x, y and z properties");
  const bool colour = ir >= 0 || ig >= 0 || ib >= 0;
  if (colour && (ir < 0 || ig < 0 || ib < 0)) throw Error(src, "the vertex element needs all of red, green and blue, or none");

  const std::string_view body = bytes.substr(h.data_offset);
  Reader reader(body, h.encoding, src);
  // Room for as many vertices as the data can hold, not for what the header claims (a count of 2^28
  // over a few bytes must not allocate gigabytes): a vertex takes at least one byte per value in
  // ascii, its scalars' and list counts' bytes in binary.
  std::size_t vertex_bytes = 0;
  for (const Property& p : vertex->properties)
    vertex_bytes += h.encoding == PlyEncoding::Ascii ? 1 : std::size_t(p.list ? p.count_type.size : p.type.size);
  const std::size_t room = static_cast<std::size_t>(std::min<std::uint64_t>(vertex->count, body.size() / vertex_bytes));
  out.cloud.xyz.reserve(room);
  if (colour) out.cloud.bgr.reserve(room);
  if (il >= 0) out.cloud.label.reserve(room);
  std::vector<double> values;
  for (const Element& e : h.elements) {
    if (e.properties.empty()) continue;  // its items hold no data (2^28 of them must not take seconds)
    values.assign(e.properties.size(), 0.0);
    for (std::uint64_t item = 0; item < e.count; ++item) {
      const std::string what = e.name + " " + std::to_string(item);
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (!p.list) {
          values[k] = reader.next(p.type, what);
          continue;
        }
        const double len = reader.next(p.count_type, what);
        if (len < 0 || len > double(kMaxListLength))
          throw Error(src, what + ": list " + shown(p.name) + " of " + std::to_string(std::int64_t(len)) + " entries");
        for (std::int64_t j = 0; j < std::int64_t(len); ++j) reader.next(p.type, what);
      }
      if (&e != vertex) continue;
      out.cloud.xyz.emplace_back(float(values[std::size_t(ix)]), float(values[std::size_t(iy)]), float(values[std::size_t(iz)]));
      if (colour) {
        const double c[3] = {values[std::size_t(ib)], values[std::size_t(ig)], values[std::size_t(ir)]};
        for (int a = 0; a < 3; ++a)
          if (c[a] < 0 || c[a] > 255) throw Error(src, what + ": colour " + std::to_string(std::int64_t(c[a])) + " is outside 0-255");
        out.cloud.bgr.emplace_back(std::uint8_t(c[0]), std::uint8_t(c[1]), std::uint8_t(c[2]));
      }
      if (il >= 0) {
        const double l = values[std::size_t(il)];
        if (l < 0) throw Error(src, what + ": label " + std::to_string(std::int64_t(l)) + " is negative");
        out.cloud.label.push_back(static_cast<std::uint32_t>(l));
      }
    }
    if (&e == vertex) break;  // later elements (faces) are not needed
  }
  return out;
}

PlyCloud readPlyFile(const std::string& path) { return parsePly(readFile(path), path); }

std::string encodePly(const PlyCloud& cloud, PlyEncoding encoding) {
  const std::string& src = cloud.source;
  const std::size_t n = cloud.cloud.xyz.size();
  const bool colour = !cloud.cloud.bgr.empty(), label = !cloud.cloud.label.empty();
  if (colour && cloud.cloud.bgr.size() != n) throw Error(src, "cannot write a PLY: colour and point counts differ");
  if (label && cloud.cloud.label.size() != n) throw Error(src, "cannot write a PLY: label and point counts differ");
  std::ostringstream head;
  head << "ply\nformat " << plyEncodingName(encoding) << " 1.0\n";
  for (const std::string& c : cloud.comments) {
    if (c.find_first_of("\r\n") != std::string::npos) throw Error(src, "cannot write a PLY: a comment holds a line break");
    head << "comment " << c << "\n";
  }
  head << "element vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (colour) head << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (label) head << "property uint label\n";
  head << "end_header\n";
  std::string out = head.str();
  const bool big = encoding == PlyEncoding::BinaryBigEndian;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = cloud.cloud.xyz[i];
    if (encoding == PlyEncoding::Ascii) {
      out += shortestFloat(p.x()) + ' ' + shortestFloat(p.y()) + ' ' + shortestFloat(p.z());
      if (colour) {
        const cv::Vec3b& c = cloud.cloud.bgr[i];
        out += ' ' + std::to_string(c[2]) + ' ' + std::to_string(c[1]) + ' ' + std::to_string(c[0]);
      }
      if (label) out += ' ' + std::to_string(cloud.cloud.label[i]);
      out += '\n';
      continue;
    }
    for (int a = 0; a < 3; ++a) appendBinary(out, p[a], big);
    if (colour)
      for (int a = 2; a >= 0; --a) out.push_back(static_cast<char>(cloud.cloud.bgr[i][a]));
    if (label) appendBinary(out, cloud.cloud.label[i], big);
  }
  return out;
}

void writePly(const std::string& path, const PlyCloud& cloud, PlyEncoding encoding) {
  PlyCloud named = cloud;
  if (named.source.empty()) named.source = path;
  writeFileAtomic(path, encodePly(named, encoding));
}

}  // namespace rgbd_people
