// The tracker + re-identification of lost tracks (pipeline/people_tracker.h).
#include "rgbd_people/config/config.h"
#include "rgbd_people/pipeline/people_tracker.h"

#include <optional>

namespace rgbd_people::track {

struct PeopleTracker::Impl {
  Tracker tracker;
  ReidOptions link_reid;
  std::optional<reid::TrackLinker> linker;
  Impl(const Config& c, const ReidOptions& signatures) : tracker(c.tracker, c.color_classifier), link_reid(signatures) {
    if (c.reid_track.enabled) linker.emplace(c.reid_track, link_reid);
  }
};

namespace {
// Without a skeletal tracker the signature is the colour histogram of each detection's samples.
ReidOptions colourSamples(const ReidOptions& reid) {
  ReidOptions o = reid;
  o.method = "global-hist";
  return o;
}
}  // namespace

PeopleTracker::PeopleTracker(const Config& config) : impl_(std::make_unique<Impl>(config, colourSamples(config.reid))) {}
PeopleTracker::PeopleTracker(const Config& config, const ReidOptions& signatures)
    : impl_(std::make_unique<Impl>(config, signatures)) {}
PeopleTracker::~PeopleTracker() = default;
PeopleTracker::PeopleTracker(PeopleTracker&&) noexcept = default;
PeopleTracker& PeopleTracker::operator=(PeopleTracker&&) noexcept = default;

TrackFrame PeopleTracker::update(const TrackerInput& input) { return link(impl_->tracker.update(input), input); }

TrackFrame PeopleTracker::update(const TrackerInput& input, const std::map<int, reid::Signature>& signatures) {
  return link(impl_->tracker.update(input), signatures);
}

TrackFrame PeopleTracker::link(const TrackFrame& tracks, const TrackerInput& input) {
  if (!impl_->linker) return tracks;
  std::map<int, reid::Signature> signatures;  // key: the detection's index in the tracker's input
  const std::vector<Detection>& dets = input.detections.detections;
  for (std::size_t j = 0; j < dets.size(); ++j)
    if (!dets[j].colors.empty()) signatures[int(j)] = reid::colorSamplesSignature(dets[j].colors, impl_->link_reid);
  return link(tracks, signatures);
}

TrackFrame PeopleTracker::link(const TrackFrame& tracks, const std::map<int, reid::Signature>& signatures) {
  return impl_->linker ? impl_->linker->update(tracks, signatures) : tracks;
}

Tracker& PeopleTracker::tracker() { return impl_->tracker; }
const Tracker& PeopleTracker::tracker() const { return impl_->tracker; }
const reid::TrackLinker* PeopleTracker::linker() const { return impl_->linker ? &*impl_->linker : nullptr; }
void PeopleTracker::setLogger(std::function<void(const std::string&)> logger) {
  impl_->tracker.setLogger(std::move(logger));
}

}  // namespace rgbd_people::track
