// Recordings with labelled actions as clip datasets (skeleton clips and flow clips).
#include "rgbd_people/action/recording_clips.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "rgbd_people/action/cloud.h"
#include "rgbd_people/action/flow_methods.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/recording.h"

namespace rgbd_people::action {

namespace fs = std::filesystem;

namespace {

// The labelled actions of all recordings, in a fixed order, with their clip identity.
struct ActionRef {
  std::size_t recording = 0;
  ActionTruth action;
  int label = -1, subject = -1, sequence = -1;
  std::string name;
};

struct Actions {
  std::vector<std::string> classes;
  std::vector<ActionRef> refs;
};

// Opens every recording of `folders` into `recs` and collects their actions.
Actions openRecordings(const std::vector<std::string>& folders, std::vector<std::unique_ptr<RecordingSource>>& recs) {
  recs.clear();
  for (const std::string& f : folders) recs.push_back(std::make_unique<RecordingSource>(f));
  Actions out;
  std::set<std::string> labels;
  for (std::size_t r = 0; r < recs.size(); ++r) {
    if (recs[r]->actions().empty()) throw Error(folders[r], "recording has no actions (actions.jsonl)");
    for (const ActionTruth& a : recs[r]->actions()) labels.insert(a.label);
  }
  out.classes.assign(labels.begin(), labels.end());
  for (std::size_t r = 0; r < recs.size(); ++r) {
    std::map<std::pair<int, std::string>, int> occurrence;
    std::vector<ActionTruth> actions = recs[r]->actions();
    std::stable_sort(actions.begin(), actions.end(), [](const ActionTruth& a, const ActionTruth& b) {
      return a.person != b.person ? a.person < b.person : a.start < b.start;
    });
    for (const ActionTruth& a : actions) {
      ActionRef ref;
      ref.recording = r;
      ref.action = a;
      ref.label = int(std::lower_bound(out.classes.begin(), out.classes.end(), a.label) - out.classes.begin());
      ref.subject = int(r) * 1000 + a.person;
      ref.sequence = occurrence[{a.person, a.label}]++;
      ref.name = fs::path(folders[r]).filename().string() + ":person" + std::to_string(a.person) + ":" + a.label +
                 ":" + std::to_string(a.start) + "-" + std::to_string(a.end);
      out.refs.push_back(std::move(ref));
    }
  }
  return out;
}

const PersonTruth* findPerson(const FrameTruth* t, int id) {
  if (!t) return nullptr;
  for (const PersonTruth& p : t->persons)
    if (p.id == id) return &p;
  return nullptr;
}

// Record positions of the frames [start, end] (frame numbers) of a recording.
std::vector<std::size_t> positionsOf(const RecordingSource& rec, std::int64_t start, std::int64_t end) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < rec.records().size(); ++i)
    if (rec.records()[i].index >= start && rec.records()[i].index <= end) out.push_back(i);
  return out;
}

}  // namespace

std::vector<std::string> recordingFolders(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw Error(folder, "no such dataset folder");
  if (isRecording(folder)) return {folder};
  std::vector<std::string> out;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec))
    if (e.is_directory(ec) && isRecording(e.path().string())) out.push_back(e.path().string());
  if (ec) throw Error(folder, "cannot list the folder: " + ec.message());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw Error(folder, "neither a recording (no recording.yaml) nor a folder of recordings");
  return out;
}

SkeletonDataset readRecordingClips(const std::string& folder, bool tracker) {
  const std::vector<std::string> folders = recordingFolders(folder);
  std::vector<std::unique_ptr<RecordingSource>> recs;
  const Actions actions = openRecordings(folders, recs);
  SkeletonDataset out;
  out.format = "recording";
  out.classes = actions.classes;
  for (const ActionRef& ref : actions.refs) {
    const RecordingSource& rec = *recs[ref.recording];
    SkeletonClip clip;
    clip.label = ref.label;
    clip.subject = ref.subject;
    clip.sequence = ref.sequence;
    clip.name = ref.name;
    double last_stamp = -1e300;
    for (std::size_t i : positionsOf(rec, ref.action.start, ref.action.end)) {
      const PersonTruth* p = findPerson(rec.truth(i), ref.action.person);
      if (!p) continue;
      const std::optional<Skeleton>& s = tracker ? p->tracker_skeleton : p->skeleton;
      if (!s || !s->finite() || !(rec.records()[i].stamp > last_stamp)) continue;
      last_stamp = rec.records()[i].stamp;
      clip.frames.push_back(*s);
      clip.frames.back().stamp = last_stamp;  // the ground truth's skeletons carry no stamp of their own
    }
    if (clip.frames.size() < 2) {
      out.warnings.push_back(ref.name + ": " + std::to_string(clip.frames.size()) + " frame(s) with a " +
                             (tracker ? "tracker skeleton" : "skeleton") + ", skipped");
      continue;
    }
    out.clips.push_back(std::move(clip));
  }
  if (out.clips.empty()) throw Error(folder, "no action clip with skeletons in the recordings");
  return out;
}

std::vector<ClipFeatures> recordingFlowClips(const std::string& folder, const std::string& method, int frames,
                                             const ActionOptions& options, std::vector<std::string>& classes,
                                             std::vector<std::string>* warnings) {
  if (!isFlowMethod(method))
    throw Error("action", "unknown flow method '" + method + "' (methods: sumflow, sumflow-raw, meanflow)");
  if (frames < 2) throw Error("action", "a flow clip needs at least 2 frames (got " + std::to_string(frames) + ")");
  options.validate();
  const std::vector<std::string> folders = recordingFolders(folder);
  std::vector<std::unique_ptr<RecordingSource>> recs;
  const Actions actions = openRecordings(folders, recs);
  classes = actions.classes;
  std::vector<ClipFeatures> out;
  for (const ActionRef& ref : actions.refs) {
    RecordingSource& rec = *recs[ref.recording];
    const std::string& src = folders[ref.recording];
    const int id = ref.action.person;
    // The person's cloud at record position i (empty when the person is not in the frame).
    auto cloudAt = [&](std::size_t i, double& height) {
      const FrameTruth* t = rec.truth(i);
      const PersonTruth* p = findPerson(t, id);
      if (!t || t->person_mask.empty())
        throw Error(src, "frame " + std::to_string(rec.records()[i].index) +
                             " has no person mask in the ground truth (flow methods need them; simulated "
                             "recordings have them)");
      Frame f;
      rec.seek(i);
      if (!rec.next(f)) throw Error(src, "frame " + std::to_string(rec.records()[i].index) + " cannot be read");
      if (f.depth.empty() || f.color.empty())
        throw Error(src, "frame " + std::to_string(f.index) + " lacks depth or colour (flow methods need both)");
      const cv::Mat ids = rec.loadTruthImage(t->person_mask);
      if (ids.size() != f.depth.size())
        throw Error(src, "person mask " + t->person_mask + " is not the depth image's size");
      cv::Mat mask;
      cv::compare(ids, cv::Scalar(id), mask, cv::CMP_EQ);
      if (p && p->height > 0) height = p->height;
      ColoredCloud c = voxelize(personCloud(f, mask), options.voxel_size);
      return c;
    };
    const std::vector<std::size_t> pos = positionsOf(rec, ref.action.start, ref.action.end);
    std::vector<std::size_t> picked;  // positions with a flow (each needs the one before it)
    for (std::size_t i : pos)
      if (i > 0) picked.push_back(i);
    if (picked.size() < 2) {
      if (warnings) warnings->push_back(ref.name + ": fewer than 2 frames with a predecessor, skipped");
      continue;
    }
    if (int(picked.size()) > frames) {
      std::vector<std::size_t> even;
      for (int j = 0; j < frames; ++j)
        even.push_back(picked[std::size_t(std::llround(double(j) * double(picked.size() - 1) / double(frames - 1)))]);
      picked = even;
    }
    ClipFeatures clip;
    clip.label = ref.label;
    clip.subject = ref.subject;
    clip.sequence = ref.sequence;
    clip.name = ref.name;
    std::vector<cv::Mat> rows;
    double height = 1.75;  // until the ground truth gives the person's
    for (std::size_t i : picked) {
      const ColoredCloud previous = cloudAt(i - 1, height);
      const ColoredCloud current = cloudAt(i, height);
      if (!(current.stamp > previous.stamp)) continue;  // repeated stamp: no velocity
      rows.push_back(flowRows(previous, current, height, options).of(method));
      clip.stamps.push_back(current.stamp);
    }
    if (rows.size() < 2) {
      if (warnings) warnings->push_back(ref.name + ": fewer than 2 flow frames, skipped");
      continue;
    }
    cv::vconcat(rows, clip.frames);
    out.push_back(std::move(clip));
  }
  if (out.empty()) throw Error(folder, "no action clip with a flow in the recordings");
  return out;
}

}  // namespace rgbd_people::action
