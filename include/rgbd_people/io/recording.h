// The project's own recording format (docs/recording-format.md): a folder with a YAML header, a
// JSON Lines frame index, 16-bit depth PNGs, colour images and optional exact ground truth.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/core/truth.h"
#include "rgbd_people/io/frame_source.h"

namespace rgbd_people {

/// recording.yaml: what the whole recording holds.
struct RecordingInfo {
  int version = 1;                 ///< format version (this library reads 1)
  std::string name;                ///< free text, e.g. the scenario name
  std::string created_by;          ///< program that wrote it
  std::string sensor_id = "camera";
  std::string frame_id = "camera_optical";
  Intrinsics depth_intrinsics;
  Intrinsics color_intrinsics;     ///< width 0 when the recording has no colour
  double depth_scale = 0.001;      ///< metres per unit of the depth PNGs
  std::string color_format = "png";///< "png" (lossless) or "jpg"
  std::size_t frame_count = 0;
  bool has_groundtruth = false;
  std::map<std::string, std::string> metadata;  ///< free key/value pairs (seed, scenario, ...)
};

/// One line of frames.jsonl.
struct FrameRecord {
  std::int64_t index = -1;
  double stamp = 0.0;
  std::string depth;  ///< relative path or empty
  std::string color;  ///< relative path or empty
  std::optional<Pose> sensor_pose;
  std::optional<Pose> odometry;
};

/// Parsers from memory (the fuzz entry points); `source` names the text in errors.
RecordingInfo parseRecordingInfo(const std::string& yaml, const std::string& source);
std::vector<FrameRecord> parseFrameIndex(const std::string& jsonl, const std::string& source);
std::vector<FrameTruth> parseGroundTruth(const std::string& jsonl, const std::string& source);
std::vector<ActionTruth> parseActions(const std::string& jsonl, const std::string& source);

/// Skeleton <-> JSON text (also used by other writers): {"set", "person", "joints": [[x,y,z,state]...],
/// "orientations": [[w,x,y,z] | null ...]}.
std::string skeletonToJson(const Skeleton& skeleton);
Skeleton skeletonFromJson(const std::string& json, const std::string& source);

/// gt/gt.txt of a recording with ground truth (MOTChallenge 9-column form, for TrackEval,
/// py-motmetrics and `eval mot`): persons less visible than this get consider = 0 (the
/// evaluation's don't care, as `eval tracking --min-visible` and `eval detect --min-visible`).
constexpr double kMotGtMinVisible = 0.5;

/// Writes a recording folder. With ground truth it also writes gt/gt.txt (kMotGtMinVisible).
/// Everything goes to `<folder>.tmp-<pid>` and is moved into place by
/// `commit()`; a writer destroyed without commit removes its temporary folder and leaves an
/// existing recording at `folder` untouched. An existing `folder` that is neither a recording nor
/// empty is refused (Error "exists and is not a recording"), unless `replace_other` (the CLI's
/// `--force`).
class RecordingWriter {
 public:
  RecordingWriter(std::string folder, RecordingInfo info, bool replace_other = false);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  /// Appends a frame (and its ground truth when given). Frames must share the header's intrinsics.
  void write(const Frame& frame, const FrameTruth* truth = nullptr, const cv::Mat* person_mask = nullptr,
             const cv::Mat* part_labels = nullptr);
  void addAction(const ActionTruth& action);
  void commit();
  std::size_t framesWritten() const { return count_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t count_ = 0;
};

/// Reads a recording folder as a FrameSource (seekable).
class RecordingSource : public FrameSource {
 public:
  explicit RecordingSource(const std::string& folder);
  ~RecordingSource() override;

  std::string name() const override { return folder_; }
  std::optional<std::size_t> frameCount() const override { return records_.size(); }
  bool next(Frame& frame) override;
  bool seekable() const override { return true; }
  void seek(std::size_t index) override;

  const RecordingInfo& info() const { return info_; }
  const std::vector<FrameRecord>& records() const { return records_; }
  /// Ground truth of frame `index` (nullptr when the recording has none for it).
  const FrameTruth* truth(std::size_t index) const;
  const std::vector<ActionTruth>& actions() const { return actions_; }
  /// Loads an image referred to by the ground truth (mask / labels) unchanged.
  cv::Mat loadTruthImage(const std::string& relative) const;

 private:
  std::string folder_;
  RecordingInfo info_;
  std::vector<FrameRecord> records_;
  std::vector<FrameTruth> truth_;
  std::map<std::int64_t, std::size_t> truth_by_index_;
  std::vector<ActionTruth> actions_;
  std::size_t next_ = 0;
};

/// Reads the ground truth of a recording folder in frame order (the frames that have it). Throws
/// Error(folder, ...) when the recording has no ground truth at all.
std::vector<FrameTruth> readRecordingTruth(const std::string& folder);

/// True when `folder` holds a recording.yaml.
bool isRecording(const std::string& folder);

}  // namespace rgbd_people
