// FrameSource: one interface over every way of getting RGB-D frames (files, recordings, simulator).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "rgbd_people/core/frame.h"

namespace rgbd_people {

/// A sequence of frames. Sources throw Error("<file>: <problem>") for bad data; a source that
/// threw stays usable for `seek()` where it is seekable.
class FrameSource {
 public:
  virtual ~FrameSource() = default;

  /// What the source reads (a path), for messages.
  virtual std::string name() const = 0;
  /// Number of frames when known in advance.
  virtual std::optional<std::size_t> frameCount() const = 0;
  /// Reads the next frame into `frame`; returns false at the end of the sequence.
  virtual bool next(Frame& frame) = 0;
  /// True when `seek()` works.
  virtual bool seekable() const { return false; }
  /// Makes frame `index` the next one returned. Throws Error for an index past the end or when the
  /// source cannot seek.
  virtual void seek(std::size_t index);
};

/// The readers' options (io/options.h).
struct SourceOptions;

/// Opener of .bag files, installed by registerBagSupport() (io/bag.h) where ROS is built.
using BagOpener = std::unique_ptr<FrameSource> (*)(const std::string& path, const SourceOptions& options);
void setBagOpener(BagOpener opener);

/// Opens whatever `path` names: a .pcd file or a folder of them, a folder of depth/colour image
/// pairs, a disparity .pgm or a folder of them, a recording folder (recording.yaml), a ROS .bag
/// (when the bag support is built and registered; else an Error says so). Throws Error
/// naming the path when it is missing, empty or of no known kind.
/// `options`: the readers' options (io/options.h); without them the defaults.
std::unique_ptr<FrameSource> openFrameSource(const std::string& path);
std::unique_ptr<FrameSource> openFrameSource(const std::string& path, const SourceOptions& options);

}  // namespace rgbd_people
