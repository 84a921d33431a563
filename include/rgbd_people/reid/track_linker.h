// Re-identification inside tracking (beyond the thesis: its stated future work). The tracker gives a
// person who leaves the view and comes back a new track; the linker keeps short galleries of
// signatures of the tracks it has seen, and when a new track has collected enough usable
// signatures it is compared with the tracks lost recently (multi-frame voting, thesis 4.1.8). A
// match gives the new track the old track's output id. docs/reid.md, "Re-identification in tracking".
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <vector>

#include "rgbd_people/core/track.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people {
struct ReidOptions;       // reid/options.h
struct ReidTrackOptions;  // reid/options.h
}  // namespace rgbd_people

namespace rgbd_people::reid {

struct TrackLinkerStats {
  std::size_t decided = 0;   ///< new tracks compared with lost ones
  std::size_t relinked = 0;  ///< of those, given a lost track's id
  std::size_t no_candidate = 0;  ///< new tracks decided while no lost track was a candidate
  std::size_t timed_out = 0;  ///< new tracks given up (hold_time passed before min_frames usable signatures)
  std::size_t from_occluded = 0;  ///< relinks whose candidate was a still-live occluded track (taken over)
  std::size_t held_frames = 0;    ///< track-frames reported as New while waiting for a decision
};

class TrackLinker {
 public:
  /// Throws Error for invalid options (ReidTrackOptions::validate, ReidOptions::validate).
  TrackLinker(const ReidTrackOptions& options, const ReidOptions& reid);
  ~TrackLinker();
  TrackLinker(TrackLinker&&) noexcept;
  TrackLinker& operator=(TrackLinker&&) noexcept;

  /// One tracker output. `signatures` holds the signature of the detection a track was associated
  /// with in this frame, keyed by that detection's index (Track::detection); detections without a
  /// usable view are simply absent. Returns `frame` with each track's id replaced by its output id
  /// (the id of the lost track it was linked to, else its own). Output ids never collide: a lost
  /// track's id is given to at most one live track.
  TrackFrame update(const TrackFrame& frame, const std::map<int, Signature>& signatures);

  /// Output id of a tracker id (itself when not linked).
  int outputId(int track_id) const;
  const TrackLinkerStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rgbd_people::reid
