// Options of the writers and drawings (videos, top-view plots).
//
// Each options struct carries its defaults in its member initialisers, next to a comment naming the
// thesis section or table they come from, and lists its members once more in `visit()` with a dotted
// key, a unit, a one-line description and the source; that list drives YAML config files, --set,
// ROS parameters, `rgbd-people config dump` and docs/parameters.md (config/config.h). `validate()`
// throws Error("<section>", "<key>: <problem and allowed range>").
#pragma once

#include <string>

#include "rgbd_people/core/option_value.h"

namespace rgbd_people {

/// Defaults of the writers and drawings.
struct OutputOptions {
  /// Frames per second of written MP4 videos when the source has no time stamps (thesis 2.4.1: 30 Hz).
  double video_fps = 30.0;
  /// Pixels per metre of the top-view trajectory plot (thesis Fig. 3.21 style).
  double topview_pixels_per_metre = 80.0;
  /// Margin around the plotted trajectories, metres.
  double topview_margin = 1.0;

  template <class V>
  void visit(V& v) {
    v("video_fps", video_fps, "Hz", "frame rate of written videos when stamps are missing", "thesis 2.4.1 (30 Hz)");
    v("topview_pixels_per_metre", topview_pixels_per_metre, "px/m", "scale of the top-view trajectory plot", "project choice (thesis Fig. 3.21)");
    v("topview_margin", topview_margin, "m", "margin around the plotted trajectories", "project choice");
  }
  /// Throws Error("output", "<key>: ...") for a value out of range. Defined in src/viz/video.cpp.
  void validate() const;
};

}  // namespace rgbd_people
