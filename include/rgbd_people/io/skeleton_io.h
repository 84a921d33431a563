// Skeleton sequences: MSR Action3D and UTKinect-Action3D readers (and labelled action segments).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/core/skeleton_sequence.h"

namespace rgbd_people {

struct IoOptions;  // io/options.h: io.default_frame_period stamps files without times

// ---- coordinate conversion (docs/formats-skeletons.md) -------------------------------------

/// Kinect SDK v1 skeleton space (x to the sensor's left, y up, z away from the sensor; metres) to
/// the project's camera optical frame (x right, y down, z forward): (x, y, z) -> (-x, -y, z), a
/// 180 degree rotation about z. Both MSR Action3D skeleton3D files and UTKinect use the SDK frame.
Eigen::Vector3d kinectSkeletonToOptical(const Eigen::Vector3d& p);

// ---- MSR Action3D: aXX_sYY_eZZ_skeleton3D.txt ----------------------------------------------

/// The 20 MSR Action3D action names, index 0 = a01 ("high arm wave") ... 19 = a20.
const std::vector<std::string>& msrAction3dActions();
/// KinectJoint index of MSR joint row `msr_row` (0-based, 0..19) of a frame.
int msrAction3dToKinect(int msr_row);

/// Numbers parsed from an MSR Action3D file name "aXX_sYY_eZZ[_...]" (directories ignored).
struct MsrSequenceName {
  int action = -1;     ///< 1..20
  int subject = -1;
  int execution = -1;
  std::string name;    ///< "aXX_sYY_eZZ"
};
/// Parses the file name; nullopt when it does not follow the scheme.
std::optional<MsrSequenceName> parseMsrAction3dName(const std::string& path);

/// Parses the text of an MSR Action3D skeleton3D file: 20 rows of `x y z c` per frame (MSR joint
/// order), in Kinect SDK skeleton space, metres. Output: Kinect20 skeletons in the camera optical
/// frame, frame = 0-based index, stamp = frame * io.default_frame_period. A frame whose 20 joints
/// are all (0,0,0) keeps a skeleton with every joint NotTracked (counted in zero_frames; all_zero
/// when every frame is so). When `source` follows the name scheme, name/action/subject/execution
/// are filled. Throws Error("<source>: line N: ...") for a wrong column count, a non-numeric or
/// non-finite value, an implausible coordinate (not metres), a truncated last frame, an empty text
/// or an action number outside 1..20.
SkeletonSequence parseMsrAction3dSkeleton(const std::string& text, const std::string& source);
SkeletonSequence parseMsrAction3dSkeleton(const std::string& text, const std::string& source, const IoOptions& io);
/// Reads one file (see parseMsrAction3dSkeleton). Throws Error naming the file when unreadable.
SkeletonSequence readMsrAction3dSkeleton(const std::string& path);
SkeletonSequence readMsrAction3dSkeleton(const std::string& path, const IoOptions& io);
/// Reads every aXX_sYY_eZZ_skeleton3D.txt of a folder, sorted by name, the action attached from
/// the file name. All-zero sequences are kept (flag all_zero). Throws Error when none is found.
std::vector<SkeletonSequence> readMsrAction3dDataset(const std::string& folder);
std::vector<SkeletonSequence> readMsrAction3dDataset(const std::string& folder, const IoOptions& io);

// ---- UTKinect-Action3D: joints_sNN_eMM.txt + actionLabel.txt -------------------------------

/// The 10 UTKinect action labels in the label file's order (walk ... clapHands).
const std::vector<std::string>& utkinectActions();

/// Parses the text of a UTKinect joints file: one row per skeleton, `frame_no` then 20 x 3
/// coordinates in Kinect SDK order and skeleton space. Output: Kinect20 in the camera optical frame,
/// frame = frame_no, stamp = frame_no * io.default_frame_period. A row whose frame number repeats
/// the previous one is dropped (the first is kept; dropped_duplicates counts them). Throws Error
/// ("<source>: line N: ...") for a wrong column count, a non-numeric / non-finite value, a frame
/// number that is not a non-negative integer or that decreases, an implausible coordinate, or an
/// empty text. A `source` named joints_sNN_eMM.txt fills name, subject and execution.
SkeletonSequence parseUtkinectJoints(const std::string& text, const std::string& source);
SkeletonSequence parseUtkinectJoints(const std::string& text, const std::string& source, const IoOptions& io);
SkeletonSequence readUtkinectJoints(const std::string& path);
SkeletonSequence readUtkinectJoints(const std::string& path, const IoOptions& io);

/// Action segments per sequence name ("s01_e01").
using UtkinectLabels = std::map<std::string, std::vector<ActionSegment>>;
/// Parses actionLabel.txt / actionLabel_modified.txt: a line `sNN_eMM` starts a sequence, then
/// lines `label: start end` (inclusive frame numbers). `label: NaN NaN` means the action is absent
/// from that sequence: no segment is produced. Throws Error("<source>: line N: ...") for anything
/// else malformed (a segment before any sequence, a repeated sequence or label, a missing or
/// non-integer number, only one NaN, start > end, extra tokens).
UtkinectLabels parseUtkinectLabels(const std::string& text, const std::string& source);
UtkinectLabels readUtkinectLabels(const std::string& path);

/// Reads every joints_sNN_eMM.txt of a folder (sorted by name) and attaches the segments of
/// `label_file` (a path relative to the folder, or absolute; empty = no labels). Throws Error
/// when no joints file is found or when the label file has no entry for a sequence.
std::vector<SkeletonSequence> readUtkinectDataset(const std::string& folder,
                                                  const std::string& label_file = "actionLabel.txt");
std::vector<SkeletonSequence> readUtkinectDataset(const std::string& folder, const std::string& label_file,
                                                  const IoOptions& io);

}  // namespace rgbd_people
