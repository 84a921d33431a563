// Recordings with labelled actions (actions.jsonl; the simulator's `actions` scenario writes them) as
// clip datasets: skeleton clips from the ground truth's skeletons, flow clips from the depth and
// colour frames with the ground truth's person masks. docs/actions.md, "Datasets".
#pragma once

#include <string>
#include <vector>

#include "rgbd_people/action/datasets.h"
#include "rgbd_people/action/sequence.h"
#include "rgbd_people/core/parameters.h"

namespace rgbd_people::action {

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

}  // namespace rgbd_people::action
