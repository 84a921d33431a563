// Dataset adapters of action recognition (docs/actions.md, "Datasets"): skeleton datasets on disk
// (UTKinect-Action3D, MSR Action3D) and the project's recordings with labelled actions, read into the
// clip datasets and streams of the action room. The readers live here, above io/ and action/, so that
// the action algorithms never include io/ (docs/architecture.md).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "rgbd_people/action/datasets.h"
#include "rgbd_people/action/online.h"
#include "rgbd_people/action/options.h"
#include "rgbd_people/action/sequence.h"
#include "rgbd_people/core/skeleton_sequence.h"
#include "rgbd_people/config/fwd.h"
#include "rgbd_people/io/options.h"

namespace rgbd_people {
class RecordingSource;
}

namespace rgbd_people::action {

/// Dataset format names accepted by readSkeletonDataset.
const std::vector<std::string>& datasetFormats();

/// UTKinect-Action3D: every labelled segment of every joints_sNN_eMM.txt (frames start..end inclusive,
/// first skeleton of each frame) is a clip; 10 classes (utkinectActions()); subject = NN,
/// sequence = MM. `label_file` as in rgbd_people::readUtkinectDataset. Segments with fewer than 2
/// frames are skipped with a warning. Throws Error(folder, ...) when the folder is missing or no clip is left.
SkeletonDataset readUtkinectClips(const std::string& folder, const std::string& label_file = "actionLabel.txt",
                                  const IoOptions& io = {});

/// MSR Action3D: every aXX_sYY_eZZ_skeleton3D.txt is a clip of action XX (20 classes,
/// msrAction3dActions()), subject YY, sequence ZZ. All-zero frames are dropped; sequences that are
/// all zero (a13_s09_e02 in the full set) or keep fewer than 2 frames are skipped with a warning.
/// Throws Error(folder, ...) when the folder is missing or no clip is left.
SkeletonDataset readMsrAction3dClips(const std::string& folder, const IoOptions& io = {});

/// The generic layout, what a user writes for their own recordings: one joints file per clip in the
/// UTKinect row layout (frame number then x y z of every joint: Kinect20, 61 columns, or NiTE 15, 46
/// columns) and labels.csv with rows `clip,label,subject[,view]` (an optional header row starting
/// with "clip"; `clip` is the file name with or without .txt). Classes are the labels, sorted.
/// Throws Error("<labels.csv>: line N: ...") for a row without a clip or a label, a bad subject, a
/// clip listed twice or whose file is missing; warns (SkeletonDataset::warnings) for a joints file
/// not in labels.csv, a clip with fewer than 2 skeleton frames and a class left without clips.
/// `labels_file` (not empty): that labels.csv instead of the folder's own, its clips relative to
/// `folder` (e.g. "a1_s1_t1/joints_sdk.txt"), for a dataset one cannot write into.
SkeletonDataset readGenericClips(const std::string& folder, const IoOptions& io = {}, const std::string& labels_file = "");

/// Reads `folder` in `format` (datasetFormats(); "recording": readRecordingClips in
/// below, tracker-like skeletons). Throws Error("action", ...) listing the names for an
/// unknown format.
SkeletonDataset readSkeletonDataset(const std::string& folder, const std::string& format, const IoOptions& io = {},
                                    const std::string& labels_file = "");

/// The recordings of a dataset folder: the folder itself when it holds a recording.yaml, else its
/// immediate sub-folders that do, sorted by name. Throws Error(folder, ...) when it is missing or holds
/// no recording.
std::vector<std::string> recordingFolders(const std::string& folder);

/// Every action of every person (actions.jsonl) of the recordings of `folder` (recordingFolders) as one
/// clip of that person's skeletons over the action's frames (inclusive): the tracker-like skeletons
/// when `tracker`, else the true ones, stamped with their frame's time; frames without one are left out. classes = the sorted labels of
/// all the recordings; subject = recording number (0-based, in recordingFolders order) * 1000 + person
/// id (each recording has its own actors, as the simulator's seeds make them); sequence = the
/// occurrence of the label for that person (0, 1, ...). Actions with fewer than 2 skeleton frames are
/// skipped with a warning. Throws Error(folder or recording, ...) when a recording has no actions or
/// no clip is left.
SkeletonDataset readRecordingClips(const std::string& folder, bool tracker = true);

/// The same clips described by a flow method (flowMethods()): `frames` frames evenly spaced over each
/// action (every frame when it has fewer; at least 2), each with the flow from the recording's frame
/// before it; the person cloud is the depth pixels under the ground truth's person mask, coloured and
/// voxelized at options.voxel_size (the thesis's person clouds); the grid is scaled with the person's
/// height from the ground truth. Label / subject / sequence / name as readRecordingClips; `classes`
/// receives the class names. Throws Error(recording, ...) for a frame without a person mask, depth or
/// colour, and Error("action", ...) for an unknown method.
std::vector<ClipFeatures> recordingFlowClips(const std::string& folder, const std::string& method, int frames,
                                             const ActionOptions& options, std::vector<std::string>& classes,
                                             std::vector<std::string>* warnings = nullptr);

/// UTKinect-Action3D sequences (readUtkinectDataset with the label file) as streams: the first
/// skeleton of every frame, truth = the label file's segments (class = index in utkinectActions()),
/// subject = the sequence's subject. Throws Error(sequence.source, ...) for an unknown label or a
/// describer that returns the wrong number of rows.
std::vector<ActionStream> utkinectStreams(const std::vector<SkeletonSequence>& sequences,
                                          const SkeletonDescriber& describe);

/// The action labels of a recording (its actions.jsonl), sorted, without repeats.
std::vector<std::string> recordingActionLabels(const RecordingSource& recording);
/// One stream per person of a recording with skeletons in its ground truth: the frames where the
/// person has a tracker skeleton (`tracker`) or a true skeleton, stamps and frame numbers of the
/// ground truth, truth = the person's actions (class = index in `classes`), subject = person id.
/// `with_truth` = false leaves truth empty (recognition: the classes need not be the recording's).
/// Throws Error(recording folder, ...) when no person has skeletons or a label is not in `classes`.
std::vector<ActionStream> recordingStreams(const RecordingSource& recording, const std::vector<std::string>& classes,
                                           const SkeletonDescriber& describe, bool tracker = true,
                                           bool with_truth = true);

/// The streams of a labelled continuous dataset for online detection, the class names (the data's
/// actions, then "none") and the no-action class (the last).
struct LabelledStreams {
  std::vector<ActionStream> streams;
  std::vector<std::string> names;
  int no_action = -1;
};
/// `format` "utkinect" (a folder of joints_sNN_eMM.txt with `label_file`, utkinectStreams) or
/// "recording" (a recording with actions.jsonl, recordingStreams of its tracker skeletons). Throws
/// Error(dir, ...) for a missing folder or a recording without actions, Error("action", ...) for an
/// unknown format.
LabelledStreams readLabelledStreams(const std::string& dir, const std::string& format, const std::string& label_file,
                                    const SkeletonDescriber& describe, const IoOptions& io);

/// Unlabelled streams of recorded skeletons: a recording's tracker skeletons (one stream per person)
/// or a UTKinect joints_sNN_eMM.txt (one stream; subject 1 when the name gives none).
std::vector<ActionStream> recordedStreams(const std::string& input, const SkeletonDescriber& describe,
                                          const IoOptions& io);

/// Per-track skeleton streams of any frame input (openFrameSource): detection, tracking and the
/// project's skeletal tracker (TrackingPipeline with skeletons on, config); a track's stream holds the
/// frames where it was given a new skeleton, subject = track id. Tracks with fewer than 2 such frames
/// are left out. `log` receives the pipeline's warnings; `frames` the number of frames read. Throws
/// Error(input, ...) for an input without frames or without any tracked person with skeletons.
/// `source` are the reader options (intrinsics, bag topics, ...; `io` is taken from config); at
/// most `max_frames` frames are read.
std::vector<ActionStream> estimatedStreams(const std::string& input, const SourceOptions& source, std::size_t max_frames,
                                           const Config& config,
                                           const SkeletonDescriber& describe,
                                           const std::function<void(const std::string&)>& log = {},
                                           std::size_t* frames = nullptr);

}  // namespace rgbd_people::action
