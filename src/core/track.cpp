#include "rgbd_people/core/track.h"

#include "rgbd_people/core/error.h"

namespace rgbd_people {

const char* toString(TrackState state) {
  switch (state) {
    case TrackState::New: return "new";
    case TrackState::Validated: return "validated";
    case TrackState::Occluded: return "occluded";
    case TrackState::Deleted: return "deleted";
  }
  return "unknown";
}

TrackState trackStateFromString(const std::string& name) {
  for (TrackState s : {TrackState::New, TrackState::Validated, TrackState::Occluded, TrackState::Deleted})
    if (name == toString(s)) return s;
  throw Error("track state", "unknown track state '" + name + "' (expected new, validated, occluded or deleted)");
}

}  // namespace rgbd_people
