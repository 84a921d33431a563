// MOTChallenge CSV writer and reader.
#include "rgbd_people/io/mot.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "rgbd_people/core/error.h"
#include "text_lines.h"
#include "rgbd_people/core/atomic_file.h"

namespace rgbd_people {
namespace {

void appendNumber(std::string& out, double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);  // shortest exact form
  out.append(buf, res.ptr);
}


std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

const char* const kColumns10[] = {"frame", "id", "bb_left", "bb_top", "bb_width", "bb_height", "conf", "x", "y", "z"};
const char* const kColumns9[] = {"frame",     "id",       "bb_left", "bb_top",    "bb_width",
                                 "bb_height", "consider", "class",   "visibility"};

class RowParser {
 public:
  RowParser(std::string source, std::vector<std::string> fields, bool gt)
      : source_(std::move(source)), fields_(std::move(fields)), gt_(gt) {}

  [[noreturn]] void fail(std::size_t col, const std::string& problem) const {
    throw Error(source_, "column " + std::to_string(col + 1) + " (" + (gt_ ? kColumns9[col] : kColumns10[col]) +
                             "): " + problem);
  }

  double number(std::size_t col) const {
    const std::string& f = fields_[col];
    if (f.empty()) fail(col, "empty value");
    double v = 0;
    const char* first = f.data();
    const char* last = f.data() + f.size();
    if (*first == '+') ++first;
    const auto res = std::from_chars(first, last, v);
    if (res.ec == std::errc::result_out_of_range) fail(col, "number out of range \"" + printableExcerpt(f, 30) + "\"");
    if (res.ec != std::errc() || res.ptr != last) fail(col, "not a number \"" + printableExcerpt(f, 30) + "\"");
    if (!std::isfinite(v)) fail(col, "non-finite number \"" + printableExcerpt(f, 30) + "\"");
    return v;
  }

  /// An integer, also accepted as a number with an integral value ("3.0", written by some tools).
  std::int64_t integer(std::size_t col, std::int64_t lo, std::int64_t hi) const {
    const double v = number(col);
    if (v != std::floor(v)) fail(col, "expected an integer, got \"" + printableExcerpt(fields_[col], 30) + "\"");
    if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail(col, "integer out of range \"" + printableExcerpt(fields_[col], 30) + "\"");
    return static_cast<std::int64_t>(v);
  }

 private:
  std::string source_;
  std::vector<std::string> fields_;
  bool gt_;
};

MotRow parseRow(const std::string& line, const std::string& source) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
    if (fields.size() > 10) break;
  }
  if (fields.size() != 10 && fields.size() != 9)
    throw Error(source, "expected 10 columns (frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z) or 9 "
                        "(MOT16/17 gt: ...,consider,class,visibility), got " +
                            (fields.size() > 10 ? std::string("more than 10") : std::to_string(fields.size())));
  const bool gt = fields.size() == 9;
  RowParser p(source, fields, gt);
  MotRow row;
  row.frame = p.integer(0, 1, std::numeric_limits<std::int64_t>::max() / 2);
  row.id = static_cast<int>(p.integer(1, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  row.box = {p.number(2), p.number(3), p.number(4), p.number(5)};
  if (row.box.width < 0) p.fail(4, "negative width");
  if (row.box.height < 0) p.fail(5, "negative height");
  row.confidence = p.number(6);
  if (gt) {
    row.ground_truth = true;
    row.consider = row.confidence != 0.0;
    row.object_class = static_cast<int>(p.integer(7, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
    row.visibility = p.number(8);
    if (row.visibility < 0.0 || row.visibility > 1.0) p.fail(8, "visibility outside [0, 1]");
  } else {
    row.xyz = {p.number(7), p.number(8), p.number(9)};
  }
  return row;
}

}  // namespace

bool MotTrackFilter::accepts(const Track& track) const {
  if (!include_empty_boxes && !(track.box.width > 0 && track.box.height > 0)) return false;
  switch (track.state) {
    case TrackState::New:
      if (!include_new) return false;
      break;
    case TrackState::Occluded:
      if (!include_occluded) return false;
      break;
    case TrackState::Deleted:
      if (!include_deleted) return false;
      break;
    case TrackState::Validated:
      break;
  }
  return include_invisible || track.visible;
}

std::vector<MotRow> toMotRows(const TrackFrame& frame, const MotTrackFilter& filter) {
  std::vector<MotRow> rows;
  for (const Track& t : frame.tracks) {
    if (!filter.accepts(t)) continue;
    MotRow r;
    r.frame = frame.frame + 1;
    r.id = t.id;
    r.box = t.box;
    r.confidence = t.confidence;
    r.xyz = t.world_xyz;
    rows.push_back(r);
  }
  return rows;
}

std::vector<MotRow> toMotRows(const DetectionFrame& frame) {
  std::vector<MotRow> rows;
  for (const Detection& d : frame.detections) {
    MotRow r;
    r.frame = frame.frame + 1;
    r.id = -1;
    r.box = d.box;
    r.confidence = d.confidence;
    r.xyz = d.world_xyz;
    rows.push_back(r);
  }
  return rows;
}

std::string toMotLine(const MotRow& row) {
  const std::string where = "mot frame " + std::to_string(row.frame) + " id " + std::to_string(row.id);
  if (row.frame < 1) throw Error(where, "MOTChallenge frames are 1-based (frame index " +
                                            std::to_string(row.frame - 1) + " is negative)");
  const cv::Rect2d& b = row.box;
  if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.width) || !std::isfinite(b.height))
    throw Error(where, "non-finite box");
  if (b.width < 0 || b.height < 0) throw Error(where, "negative box size");
  std::string s = std::to_string(row.frame) + "," + std::to_string(row.id);
  for (double v : {b.x, b.y, b.width, b.height}) {
    s += ',';
    appendNumber(s, v);
  }
  s += ',';
  appendNumber(s, std::isfinite(row.confidence) ? row.confidence : -1.0);
  if (row.ground_truth) {
    if (!std::isfinite(row.visibility)) throw Error(where, "non-finite visibility");
    s += ',' + std::to_string(row.object_class) + ',';
    appendNumber(s, row.visibility);
  } else {
    for (int i = 0; i < 3; ++i) {
      s += ',';
      appendNumber(s, std::isfinite(row.xyz[i]) ? row.xyz[i] : -1.0);
    }
  }
  return s;
}

std::vector<MotRow> parseMot(const std::string& text, const std::string& source) {
  std::vector<MotRow> rows;
  io_detail::forEachNonBlankLine(text, [&](std::size_t line_no, const std::string& line) {
    rows.push_back(parseRow(line, source + ":" + std::to_string(line_no)));
  });
  return rows;
}

std::vector<MotRow> readMot(const std::string& path) { return parseMot(readFile(path), path); }

// ---- writer --------------------------------------------------------------------------------------

MotWriter::MotWriter() = default;
MotWriter::MotWriter(const std::string& path) { open(path); }
MotWriter::~MotWriter() = default;

void MotWriter::open(const std::string& path) {
  file_.reset();
  rows_ = 0;
  path_ = path;
  file_ = std::make_unique<AtomicFile>(path);
  if (!file_->stream()) throw Error(path, "cannot open " + file_->tempPath() + " for writing");
}

void MotWriter::write(const MotRow& row) {
  if (!file_) throw Error(path_.empty() ? "mot writer" : path_, "write() on a writer that is not open");
  std::string line;
  try {
    line = toMotLine(row);
  } catch (const Error& e) {
    throw Error(path_, e.source() + ": " + e.problem());
  }
  file_->writeLine(line);
  ++rows_;
}

void MotWriter::write(const TrackFrame& frame, const MotTrackFilter& filter) {
  for (const MotRow& r : toMotRows(frame, filter)) write(r);
}

void MotWriter::write(const DetectionFrame& frame) {
  for (const MotRow& r : toMotRows(frame)) write(r);
}

void MotWriter::commit() {
  if (!file_) {
    if (path_.empty()) throw Error("mot writer", "commit() on a writer that was never opened");
    return;
  }
  file_->commit();
  file_.reset();
}

void writeMot(const std::string& path, const std::vector<TrackFrame>& frames, const MotTrackFilter& filter) {
  MotWriter w(path);
  for (const TrackFrame& f : frames) w.write(f, filter);
  w.commit();
}

void writeMot(const std::string& path, const std::vector<DetectionFrame>& frames) {
  MotWriter w(path);
  for (const DetectionFrame& f : frames) w.write(f);
  w.commit();
}

}  // namespace rgbd_people
