// JSON Lines output of detections and tracks: one JSON object per frame, one frame per line
// (docs/output-formats.md gives the schemas).
//
// Non-finite numbers (NaN, +-Inf) are written as `null` and read back as NaN, so every written
// line is valid JSON. Doubles are written in the shortest form that reads back to the same value,
// so a write/read round trip is exact (except that +-Inf comes back as NaN).
//
// The readers are strict: a line that is not valid JSON, lacks a required member, has a member of
// the wrong type or an unknown member throws Error("<source>:<line>", problem). Blank lines are
// skipped.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/track.h"

namespace rgbd_people {

class AtomicFile;

/// One frame of detections as one JSON line (no trailing newline). Throws Error("detections", ...)
/// when a string (a sensor id) is not valid UTF-8.
std::string toJsonLine(const DetectionFrame& frame);
/// One frame of tracks as one JSON line (no trailing newline). A track with a skeleton gets a
/// "skeleton" member (docs/output-formats.md, "Skeletons in tracks").
std::string toJsonLine(const TrackFrame& frame);
/// A skeleton as the JSON object of a track's "skeleton" member (joint set, frame id, joints by name
/// with position, state and orientation), one line.
std::string skeletonJsonObject(const Skeleton& skeleton);

/// Parses JSON Lines text holding detection frames; `source` names the text in errors
/// ("<source>:<line>: <problem>").
std::vector<DetectionFrame> parseDetectionsJsonl(const std::string& text, const std::string& source);
/// Reads a detections .jsonl file (errors name "<path>:<line>").
std::vector<DetectionFrame> readDetectionsJsonl(const std::string& path);
/// Parses JSON Lines text holding track frames.
std::vector<TrackFrame> parseTracksJsonl(const std::string& text, const std::string& source);
/// Reads a tracks .jsonl file.
std::vector<TrackFrame> readTracksJsonl(const std::string& path);

/// Streams frames to a .jsonl file through AtomicFile: the lines go to a temporary file that
/// `commit()` renames onto the final path. A writer destroyed without `commit()` (an error, an
/// interrupted run) removes its temporary file and leaves whatever was at the path untouched.
///
/// Frame is DetectionFrame or TrackFrame (the two explicit instantiations).
template <class Frame>
class JsonlWriter {
 public:
  JsonlWriter();
  /// Same as default construction followed by open(path).
  explicit JsonlWriter(const std::string& path);
  ~JsonlWriter();
  JsonlWriter(const JsonlWriter&) = delete;
  JsonlWriter& operator=(const JsonlWriter&) = delete;
  JsonlWriter(JsonlWriter&&) noexcept;
  JsonlWriter& operator=(JsonlWriter&&) noexcept;

  /// Starts writing `path` (a previous uncommitted file is discarded). Throws Error(path, ...).
  void open(const std::string& path);
  /// Appends one line. Throws Error(path, ...) when not open or when writing fails.
  void write(const Frame& frame);
  /// Flushes and renames the temporary file onto the path. Throws Error(path, ...) on failure.
  void commit();
  /// Same as commit() (for code that reads better with close()).
  void close() { commit(); }

  bool isOpen() const { return file_ != nullptr; }
  /// Lines written since open().
  std::size_t frameCount() const { return count_; }
  /// The final path ("" before open()).
  const std::string& path() const { return path_; }

 private:
  std::unique_ptr<AtomicFile> file_;
  std::string path_;
  std::size_t count_ = 0;
};

using DetectionsJsonlWriter = JsonlWriter<DetectionFrame>;
using TracksJsonlWriter = JsonlWriter<TrackFrame>;

extern template class JsonlWriter<DetectionFrame>;
extern template class JsonlWriter<TrackFrame>;

}  // namespace rgbd_people
