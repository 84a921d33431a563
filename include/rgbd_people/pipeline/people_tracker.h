// The tracking stage of every front end: the multi-person tracker (thesis 3.5-3.7) followed, when
// reid_track.enabled, by re-identification of new tracks against recently lost ones (beyond the
// thesis: its stated future work 4.3; docs/tracking.md, "Re-identification of lost tracks"). One code
// path for `rgbd-people track` (through TrackingPipeline), the tracking benchmark and the ROS
// tracker node.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "rgbd_people/config/fwd.h"
#include "rgbd_people/core/track.h"
#include "rgbd_people/reid/signature.h"
#include "rgbd_people/reid/track_linker.h"
#include "rgbd_people/track/tracker.h"

namespace rgbd_people {
struct ReidOptions;       // reid/options.h
struct ReidTrackOptions;  // reid/options.h
}  // namespace rgbd_people

namespace rgbd_people::track {

class PeopleTracker {
 public:
  /// The tracker with config.tracker and config.color_classifier; with config.reid_track.enabled a
  /// reid::TrackLinker (config.reid_track, config.reid). Throws Error for invalid options.
  explicit PeopleTracker(const Config& config);
  /// The same with the linker comparing signatures of another method: `signatures` are the options the
  /// caller's signatures were computed with (update(input, signatures)); the tracking benchmark's
  /// signatures of config.reid.method.
  PeopleTracker(const Config& config, const ReidOptions& signatures);
  ~PeopleTracker();
  PeopleTracker(PeopleTracker&&) noexcept;
  PeopleTracker& operator=(PeopleTracker&&) noexcept;

  /// Tracks one frame's detections (Tracker::update), then, when linking is on, gives new tracks the
  /// ids of the lost tracks they match. The signature of a detection is the colour histogram of its
  /// own colour samples (Detection::colors; reid::colorSamplesSignature with method global-hist): the
  /// live path needs no skeleton. Detections without colour samples take part without a signature.
  TrackFrame update(const TrackerInput& input);
  /// The same with the signatures given by the caller, keyed by the detection's index in
  /// input.detections (Track::detection): signatures computed elsewhere (the benchmark's cached ones).
  TrackFrame update(const TrackerInput& input, const std::map<int, reid::Signature>& signatures);

  /// The re-identification step alone, on the tracker's output `tracks` for `input` (tracker() updated
  /// by the caller): what update() does after Tracker::update. `tracks` unchanged when linking is off.
  TrackFrame link(const TrackFrame& tracks, const TrackerInput& input);
  TrackFrame link(const TrackFrame& tracks, const std::map<int, reid::Signature>& signatures);

  Tracker& tracker();
  const Tracker& tracker() const;
  /// The linker (nullptr when reid_track.enabled is off).
  const reid::TrackLinker* linker() const;
  void setLogger(std::function<void(const std::string&)> logger);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rgbd_people::track
