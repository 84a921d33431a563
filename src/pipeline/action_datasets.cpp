// Dataset adapters of action recognition: skeleton datasets and recordings as clips and streams.
// docs/actions.md, section "Datasets".
#include "rgbd_people/config/config.h"
#include "rgbd_people/pipeline/action_datasets.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "rgbd_people/action/cloud.h"
#include "rgbd_people/action/flow_methods.h"
#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/io/skeleton_io.h"
#include "rgbd_people/pipeline/tracking_pipeline.h"

namespace rgbd_people::action {

namespace fs = std::filesystem;

namespace {

bool allZero(const Skeleton& s) {
  for (const Joint& j : s.joints())
    if (j.position.x() != 0 || j.position.y() != 0 || j.position.z() != 0) return false;
  return true;
}

}  // namespace

const std::vector<std::string>& datasetFormats() {
  static const std::vector<std::string> names = {"utkinect", "msr-action3d", "generic", "recording"};
  return names;
}

SkeletonDataset readUtkinectClips(const std::string& folder, const std::string& label_file, const IoOptions& io) {
  SkeletonDataset out;
  out.format = "utkinect";
  const std::vector<SkeletonSequence> sequences = rgbd_people::readUtkinectDataset(folder, label_file, io);
  // The class set comes from the data: UTKinect's ten in their order, then any other label of the
  // label file (sorted), so that a dataset of one's own laid out like UTKinect keeps its classes.
  out.classes = utkinectActions();
  std::set<std::string> others;
  for (const SkeletonSequence& seq : sequences)
    for (const ActionSegment& seg : seq.segments)
      if (std::find(out.classes.begin(), out.classes.end(), seg.label) == out.classes.end()) others.insert(seg.label);
  out.classes.insert(out.classes.end(), others.begin(), others.end());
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
  const std::vector<SkeletonSequence> sequences = rgbd_people::readMsrAction3dDataset(folder, io);
  // Classes 1..max(20, the largest action number); names from classes.txt beside the files (one per
  // line, line k = action k) when present, else MSR Action3D's own and "a21", "a22", ... beyond them.
  int largest = 0;
  for (const SkeletonSequence& seq : sequences) largest = std::max(largest, seq.action_index);
  const fs::path names_file = fs::path(folder) / "classes.txt";
  std::error_code ec;
  if (fs::is_regular_file(names_file, ec)) {
    std::istringstream in(readFile(names_file.string()));
    for (std::string line; std::getline(in, line);) {
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
      std::size_t b = 0;
      while (b < line.size() && (line[b] == ' ' || line[b] == '\t')) ++b;
      if (b < line.size()) out.classes.push_back(line.substr(b));
    }
    if (int(out.classes.size()) < largest)
      throw Error(names_file.string(), "names " + std::to_string(out.classes.size()) + " actions but action " +
                                           std::to_string(largest) + " appears in the file names");
  } else {
    out.classes = msrAction3dActions();
    for (int k = int(out.classes.size()) + 1; k <= largest; ++k) out.classes.push_back("a" + std::to_string(k));
  }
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

SkeletonDataset readGenericClips(const std::string& folder, const IoOptions& io, const std::string& labels_file) {
  SkeletonDataset out;
  out.format = "generic";
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw Error(folder, "no such dataset folder");
  const fs::path labels = labels_file.empty() ? fs::path(folder) / "labels.csv" : fs::path(labels_file);
  if (!labels_file.empty() && !fs::is_regular_file(labels, ec)) throw Error(labels_file, "no such labels file");
  if (!fs::is_regular_file(labels, ec))
    throw Error(folder, "no labels.csv (the generic layout: one joints file per clip and labels.csv with clip,label,subject[,view]; docs/actions.md)");
  const std::string source = labels.string();
  struct Row {
    std::string clip, label, view;
    int subject = -1;
    std::size_t line = 0;
  };
  std::vector<Row> rows;
  std::set<std::string> seen;
  std::istringstream in(readFile(source));
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) {
      const std::size_t b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t");
      f.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
    }
    const std::string where = "line " + std::to_string(line_no) + ": ";
    if (line_no == 1 && !f.empty() && f[0] == "clip") continue;  // the header
    if (f.size() < 3 || f.size() > 4) throw Error(source, where + "expected clip,label,subject[,view], got '" + line + "'");
    Row r;
    r.clip = f[0];
    r.label = f[1];
    r.view = f.size() == 4 ? f[3] : "";
    r.line = line_no;
    if (r.clip.empty()) throw Error(source, where + "a label without a clip");
    if (r.label.empty()) throw Error(source, where + "clip " + r.clip + " has no label");
    try {
      std::size_t used = 0;
      r.subject = std::stoi(f[2], &used);
      if (used != f[2].size() || r.subject < 0) throw std::invalid_argument("subject");
    } catch (const std::exception&) {
      throw Error(source, where + "subject '" + f[2] + "' is not a non-negative integer");
    }
    if (!seen.insert(r.clip).second) throw Error(source, where + "clip " + r.clip + " listed twice");
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throw Error(source, "no clip listed");
  std::set<std::string> names;
  for (const Row& r : rows) names.insert(r.label);
  out.classes.assign(names.begin(), names.end());
  // Joints files in the folder that labels.csv does not name: a clip without a label (a labels file of
  // its own may list a part of a dataset: then nothing is said).
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (!labels_file.empty()) break;
    if (!e.is_regular_file() || e.path().extension() != ".txt") continue;
    const std::string stem = e.path().stem().string(), file = e.path().filename().string();
    if (!seen.count(stem) && !seen.count(file))
      out.warnings.push_back(e.path().string() + ": not in labels.csv (a clip without a label): skipped");
  }
  std::map<int, std::size_t> per_class;
  for (const Row& r : rows) {
    fs::path file = fs::path(folder) / r.clip;
    if (!fs::is_regular_file(file, ec)) file += ".txt";
    if (!fs::is_regular_file(file, ec))
      throw Error(source, "line " + std::to_string(r.line) + ": clip " + r.clip + ": no such joints file in " + folder);
    const SkeletonSequence seq = readUtkinectJoints(file.string(), io);
    SkeletonClip clip;
    clip.label = static_cast<int>(std::find(out.classes.begin(), out.classes.end(), r.label) - out.classes.begin());
    clip.subject = r.subject;
    clip.sequence = static_cast<int>(r.line);
    clip.name = r.clip + ":" + r.label;
    for (const SkeletonFrame& f : seq.frames)
      if (!f.skeletons.empty() && !allZero(f.skeletons.front())) clip.frames.push_back(f.skeletons.front());
    if (clip.frames.size() < 2) {
      out.warnings.push_back(file.string() + ": " + std::to_string(clip.frames.size()) + " non-zero skeleton frames (needs 2): skipped");
      continue;
    }
    ++per_class[clip.label];
    out.clips.push_back(std::move(clip));
  }
  for (std::size_t c = 0; c < out.classes.size(); ++c)
    if (!per_class.count(static_cast<int>(c))) out.warnings.push_back(source + ": class " + out.classes[c] + " has no usable clip");
  if (out.clips.empty()) throw Error(folder, "no usable clip (all skipped)");
  return out;
}

SkeletonDataset readSkeletonDataset(const std::string& folder, const std::string& format, const IoOptions& io,
                                    const std::string& labels_file) {
  if (!labels_file.empty() && format != "generic") throw Error("--labels", "goes with --format generic");
  if (format == "generic") return readGenericClips(folder, io, labels_file);
  if (format == "utkinect") return readUtkinectClips(folder, "actionLabel.txt", io);
  if (format == "msr-action3d") return readMsrAction3dClips(folder, io);
  if (format == "recording") return readRecordingClips(folder);
  throw Error("action", "unknown dataset format '" + format + "' (names: utkinect, msr-action3d, generic, recording)");
}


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

std::vector<ActionStream> utkinectStreams(const std::vector<SkeletonSequence>& sequences,
                                          const SkeletonDescriber& describe) {
  const std::vector<std::string>& names = utkinectActions();
  std::vector<ActionStream> out;
  for (const SkeletonSequence& q : sequences) {
    ActionStream s;
    s.name = q.name;
    s.subject = q.subject;
    std::vector<Skeleton> skeletons;
    for (const SkeletonFrame& f : q.frames) {
      if (f.skeletons.empty()) continue;
      skeletons.push_back(f.skeletons.front());
      s.stamps.push_back(f.stamp);
      s.frame_numbers.push_back(f.frame);
    }
    if (skeletons.empty()) throw Error(q.source, "sequence has no skeletons");
    for (const ActionSegment& seg : q.segments) {
      const auto it = std::find(names.begin(), names.end(), seg.label);
      if (it == names.end()) throw Error(q.source, "unknown UTKinect action '" + seg.label + "'");
      s.truth.push_back({int(it - names.begin()), seg.start, seg.end});
    }
    describeStream(s, describe, skeletons, q.source);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<std::string> recordingActionLabels(const RecordingSource& recording) {
  std::set<std::string> labels;
  for (const ActionTruth& a : recording.actions()) labels.insert(a.label);
  return {labels.begin(), labels.end()};
}

std::vector<ActionStream> recordingStreams(const RecordingSource& recording, const std::vector<std::string>& classes,
                                           const SkeletonDescriber& describe, bool tracker, bool with_truth) {
  const std::string src = recording.name();
  struct Person {
    std::vector<Skeleton> skeletons;
    std::vector<double> stamps;
    std::vector<std::int64_t> frames;
  };
  std::map<int, Person> persons;
  for (std::size_t i = 0; i < recording.records().size(); ++i) {
    const FrameTruth* t = recording.truth(i);
    if (!t) continue;
    for (const PersonTruth& p : t->persons) {
      const std::optional<Skeleton>& sk = tracker ? p.tracker_skeleton : p.skeleton;
      if (!sk) continue;
      Person& q = persons[p.id];
      if (!q.stamps.empty() && !(t->stamp > q.stamps.back())) continue;  // repeated stamp: keep the first
      q.skeletons.push_back(*sk);
      q.stamps.push_back(t->stamp);
      q.frames.push_back(t->index);
    }
  }
  if (persons.empty())
    throw Error(src, std::string("no person has a ") + (tracker ? "tracker skeleton" : "skeleton") +
                         " in the ground truth");
  std::vector<ActionStream> out;
  for (auto& [id, q] : persons) {
    ActionStream s;
    s.name = src + " person " + std::to_string(id);
    s.subject = id;
    s.stamps = std::move(q.stamps);
    s.frame_numbers = std::move(q.frames);
    for (const ActionTruth& a : recording.actions()) {
      if (a.person != id || !with_truth) continue;
      const auto it = std::find(classes.begin(), classes.end(), a.label);
      if (it == classes.end()) throw Error(src, "action '" + a.label + "' is not one of the classifier's classes");
      s.truth.push_back({int(it - classes.begin()), a.start, a.end});
    }
    describeStream(s, describe, q.skeletons, src);
    out.push_back(std::move(s));
  }
  return out;
}

LabelledStreams readLabelledStreams(const std::string& dir, const std::string& format, const std::string& label_file,
                                    const SkeletonDescriber& describe, const IoOptions& io) {
  LabelledStreams d;
  if (format == "utkinect") {
    if (!fs::is_directory(dir)) throw Error(dir, "not a folder (UTKinect-Action3D: joints_sNN_eMM.txt + actionLabel.txt)");
    d.streams = utkinectStreams(readUtkinectDataset(dir, label_file, io), describe);
    d.names = utkinectActions();
  } else if (format == "recording") {
    if (!isRecording(dir)) throw Error(dir, "not a recording (no recording.yaml)");
    RecordingSource rec(dir);
    d.names = recordingActionLabels(rec);
    if (d.names.empty()) throw Error(dir, "recording has no actions (actions.jsonl)");
    d.streams = recordingStreams(rec, d.names, describe, true);
  } else {
    throw Error("action", "unknown dataset format '" + format + "' (known: utkinect, recording)");
  }
  d.no_action = int(d.names.size());
  d.names.push_back("none");
  return d;
}

std::vector<ActionStream> recordedStreams(const std::string& input, const SkeletonDescriber& describe,
                                          const IoOptions& io) {
  if (isRecording(input)) {
    RecordingSource rec(input);
    return recordingStreams(rec, {}, describe, true, false);
  }
  SkeletonSequence q = readUtkinectJoints(input, io);
  q.segments.clear();
  std::vector<ActionStream> streams = utkinectStreams({q}, describe);
  if (streams.front().subject < 0) streams.front().subject = 1;
  return streams;
}

std::vector<ActionStream> estimatedStreams(const std::string& input, const SourceOptions& source_options, std::size_t max_frames,
                                           const Config& config, const SkeletonDescriber& describe,
                                           const std::function<void(const std::string&)>& log, std::size_t* frames) {
  track::TrackingPipeline pipeline(config);
  pipeline.enableSkeletons(true);
  if (log) pipeline.setLogger(log);
  SourceOptions so = source_options;
  so.io = config.io;
  auto source = openFrameSource(input, so);
  struct Person {
    std::vector<Skeleton> skeletons;
    std::vector<double> stamps;
    std::vector<std::int64_t> frames;
  };
  std::map<int, Person> persons;
  Frame f;
  std::size_t n = 0;
  while (n < max_frames && source->next(f)) {
    ++n;
    const track::PipelineResult r = pipeline.process(f);
    for (const Track& t : r.tracks.tracks) {
      if (t.state != TrackState::Validated || !t.skeleton || t.skeleton->stamp != f.stamp) continue;
      Person& p = persons[t.id];
      if (!p.stamps.empty() && !(f.stamp > p.stamps.back())) continue;
      p.skeletons.push_back(*t.skeleton);
      p.stamps.push_back(f.stamp);
      p.frames.push_back(f.index);
    }
  }
  if (n == 0) throw Error(input, "holds no frames");
  std::vector<ActionStream> out;
  for (auto& [id, p] : persons) {
    if (p.skeletons.size() < 2) continue;
    ActionStream s;
    s.name = input + " track " + std::to_string(id);
    s.subject = id;
    s.frames = describe(p.skeletons);
    if (s.frames.rows != int(p.skeletons.size()))
      throw Error(input, "the descriptor gave " + std::to_string(s.frames.rows) + " rows for " +
                             std::to_string(p.skeletons.size()) + " skeletons");
    s.stamps = std::move(p.stamps);
    s.frame_numbers = std::move(p.frames);
    out.push_back(std::move(s));
  }
  if (frames) *frames = n;
  if (out.empty()) throw Error(input, "no tracked person was given skeletons");
  return out;
}

}  // namespace rgbd_people::action
