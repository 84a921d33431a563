// Pluggable appearance terms of the tracker's association cost (thesis eq. 3.6: the alpha c_online
// term). The thesis's online colour classifier is one implementation; re-identification signatures
// (thesis ch. 4) join the cost the same way. docs/tracking.md.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/track/options.h"

namespace rgbd_people::track {

/// One appearance term. The tracker calls, per processed frame: beginFrame() with the frame's
/// detections, cost() for each gated (track, detection) pair, then for each association
/// learn()/addTrack(), and removeTrack() when a track is deleted. Costs are unitless; the tracker
/// multiplies them by the term's weight. Lower is more alike; the thesis's colour term is in [-1, 1].
class AppearanceTerm {
 public:
  virtual ~AppearanceTerm() = default;
  /// A short name for logs and tables ("online-color", ...).
  virtual std::string name() const = 0;
  /// The detections of the frame being processed (indices below refer to them).
  virtual void beginFrame(const std::vector<Detection>& detections) = 0;
  /// Cost of associating track `track_id` with detection `detection` of the current frame.
  virtual double cost(int track_id, std::size_t detection) const = 0;
  /// A new track starts from detection `detection` of the current frame.
  virtual void addTrack(int track_id, std::size_t detection) = 0;
  /// After association: track `track_id` was associated with `detection`; `others` are the indices
  /// of the frame's other detections (negatives for a discriminative model).
  virtual void learn(int track_id, std::size_t detection, const std::vector<std::size_t>& others) = 0;
  virtual void removeTrack(int track_id) = 0;
};

/// The colour appearance of thesis 3.5 in one of three modes (TrackerOptions::appearance):
/// "online" (an OnlineColorClassifier per track, updated every association; cost = -confidence),
/// "fixed" (the same, trained only from the first detection, thesis 3.9.3), "bhattacharyya" (the
/// Bhattacharyya distance between the detection's histogram and the histogram of the track's last
/// associated detection, mapped to [-1, 1] as 2 d - 1, thesis 3.9.3). Throws Error for another mode or invalid options.
std::unique_ptr<AppearanceTerm> makeColorAppearance(AppearanceMode mode, const ColorClassifierOptions& options,
                                                    std::uint64_t seed);

}  // namespace rgbd_people::track
