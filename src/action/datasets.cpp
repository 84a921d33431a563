// Skeleton action datasets as labelled clips. docs/actions.md, section "Datasets".
#include "rgbd_people/action/datasets.h"

#include <algorithm>

#include "rgbd_people/action/recording_clips.h"
#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/skeleton_io.h"

namespace rgbd_people::action {
namespace {

bool allZero(const Skeleton& s) {
  for (const Joint& j : s.joints())
    if (j.position.x() != 0 || j.position.y() != 0 || j.position.z() != 0) return false;
  return true;
}

}  // namespace

const std::vector<std::string>& datasetFormats() {
  static const std::vector<std::string> names = {"utkinect", "msr-action3d", "recording"};
  return names;
}

SkeletonDataset readUtkinectClips(const std::string& folder, const std::string& label_file, const IoOptions& io) {
  SkeletonDataset out;
  out.format = "utkinect";
  out.classes = utkinectActions();
  const std::vector<SkeletonSequence> sequences = rgbd_people::readUtkinectDataset(folder, label_file, io);
  for (const SkeletonSequence& seq : sequences) {
    for (const ActionSegment& seg : seq.segments) {
      const auto it = std::find(out.classes.begin(), out.classes.end(), seg.label);
      if (it == out.classes.end()) {
        out.warnings.push_back(seq.source + ": unknown action '" + seg.label + "' skipped");
        continue;
      }
      SkeletonClip clip;
      clip.label = static_cast<int>(it - out.classes.begin());
      clip.subject = seq.subject;
      clip.sequence = seq.execution;
      clip.name = seq.name + ":" + seg.label;
      for (const SkeletonFrame& f : seq.frames)
        if (f.frame >= seg.start && f.frame <= seg.end && !f.skeletons.empty() && !allZero(f.skeletons.front()))
          clip.frames.push_back(f.skeletons.front());
      if (clip.frames.size() < 2) {
        out.warnings.push_back(seq.source + ": " + seg.label + " (frames " + std::to_string(seg.start) + ".." +
                               std::to_string(seg.end) + ") has " + std::to_string(clip.frames.size()) +
                               " skeleton frames: skipped");
        continue;
      }
      out.clips.push_back(std::move(clip));
    }
  }
  if (out.clips.empty()) throw Error(folder, "no labelled action clip found");
  return out;
}

SkeletonDataset readMsrAction3dClips(const std::string& folder, const IoOptions& io) {
  SkeletonDataset out;
  out.format = "msr-action3d";
  out.classes = msrAction3dActions();
  const std::vector<SkeletonSequence> sequences = rgbd_people::readMsrAction3dDataset(folder, io);
  for (const SkeletonSequence& seq : sequences) {
    if (seq.all_zero) {
      out.warnings.push_back(seq.source + ": every frame is all zeros: skipped");
      continue;
    }
    if (seq.action_index < 1 || seq.action_index > static_cast<int>(out.classes.size())) {
      out.warnings.push_back(seq.source + ": no action number in the name: skipped");
      continue;
    }
    SkeletonClip clip;
    clip.label = seq.action_index - 1;
    clip.subject = seq.subject;
    clip.sequence = seq.execution;
    clip.name = seq.name.empty() ? seq.source : seq.name;
    for (const SkeletonFrame& f : seq.frames)
      if (!f.skeletons.empty() && !allZero(f.skeletons.front())) clip.frames.push_back(f.skeletons.front());
    if (clip.frames.size() < 2) {
      out.warnings.push_back(seq.source + ": fewer than 2 non-zero frames: skipped");
      continue;
    }
    out.clips.push_back(std::move(clip));
  }
  if (out.clips.empty()) throw Error(folder, "no usable MSR Action3D sequence (all skipped)");
  return out;
}

SkeletonDataset readSkeletonDataset(const std::string& folder, const std::string& format, const IoOptions& io) {
  if (format == "utkinect") return readUtkinectClips(folder, "actionLabel.txt", io);
  if (format == "msr-action3d") return readMsrAction3dClips(folder, io);
  if (format == "recording") return readRecordingClips(folder);
  throw Error("action", "unknown dataset format '" + format + "' (names: utkinect, msr-action3d, recording)");
}

std::vector<ClipFeatures> datasetFeatures(const SkeletonDataset& dataset, const std::string& method,
                                          const ActionOptions& options) {
  std::vector<ClipFeatures> out;
  out.reserve(dataset.clips.size());
  for (const SkeletonClip& clip : dataset.clips) {
    ClipFeatures f = skeletonClipFeatures(clip.frames, method, options, clip.name);
    f.label = clip.label;
    f.subject = clip.subject;
    f.sequence = clip.sequence;
    f.name = clip.name;
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace rgbd_people::action
