// MOTChallenge CSV for 2D boxes (docs/output-formats.md).
//
// Tracker / detection form, 10 columns:  frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z
// MOT16/17 ground-truth form, 9 columns:  frame,id,bb_left,bb_top,bb_width,bb_height,consider,class,visibility
//
// MOTChallenge frames are 1-based: the writers write `frame + 1` for the project's 0-based frame
// index, and the readers return the file's 1-based number in MotRow::frame (use
// MotRow::frameIndex() for the 0-based index). Detections are written with id -1. Unknown world
// coordinates are written as -1 (the MOTChallenge convention).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/mot_row.h"
#include "rgbd_people/core/track.h"

namespace rgbd_people {

class AtomicFile;

/// Which tracks the MOT writers emit.
struct MotTrackFilter {
  bool include_new = true;        ///< tracks in state New (not yet validated)
  bool include_occluded = true;   ///< tracks in state Occluded
  bool include_deleted = false;   ///< tracks in state Deleted
  bool include_invisible = true;  ///< tracks not associated with a detection in this frame
  bool include_empty_boxes = false;  ///< tracks without a box in this image (out of view / long occluded)
  bool accepts(const Track& track) const;
};

/// MOT rows of one frame of tracks (frame + 1, id, box, confidence, world_xyz).
std::vector<MotRow> toMotRows(const TrackFrame& frame, const MotTrackFilter& filter = {});
/// MOT rows of one frame of detections (id -1, world_xyz).
std::vector<MotRow> toMotRows(const DetectionFrame& frame);

/// One CSV line (no newline) in the 10-column form, or the 9-column form when row.ground_truth.
/// Numbers are written in their shortest exact form. Throws Error("mot", ...) for a non-finite box
/// or confidence; non-finite world coordinates are written as -1.
std::string toMotLine(const MotRow& row);

/// Parses MOTChallenge CSV text (10- or 9-column rows; blank lines skipped; spaces around values
/// allowed). Throws Error("<source>:<line>", problem) for a malformed row.
std::vector<MotRow> parseMot(const std::string& text, const std::string& source);
/// Reads a MOTChallenge CSV file.
std::vector<MotRow> readMot(const std::string& path);

/// Streams MOT rows to a file through AtomicFile (no file appears until commit(); a writer
/// destroyed without commit() leaves an existing file untouched).
class MotWriter {
 public:
  MotWriter();
  explicit MotWriter(const std::string& path);
  ~MotWriter();
  MotWriter(const MotWriter&) = delete;
  MotWriter& operator=(const MotWriter&) = delete;

  void open(const std::string& path);
  void write(const TrackFrame& frame, const MotTrackFilter& filter = {});
  void write(const DetectionFrame& frame);
  void write(const MotRow& row);
  void commit();
  void close() { commit(); }
  bool isOpen() const { return file_ != nullptr; }
  std::size_t rowCount() const { return rows_; }

 private:
  std::unique_ptr<AtomicFile> file_;
  std::string path_;
  std::size_t rows_ = 0;
};

/// Writes all frames to `path` atomically.
void writeMot(const std::string& path, const std::vector<TrackFrame>& frames, const MotTrackFilter& filter = {});
void writeMot(const std::string& path, const std::vector<DetectionFrame>& frames);

}  // namespace rgbd_people
