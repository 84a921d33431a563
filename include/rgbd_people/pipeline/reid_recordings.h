// Re-identification on recordings with ground truth (docs/reid.md, "On recordings"): the person views
// of a recording, their signatures per method and their long-term samples. What `rgbd-people reid
// eval|enroll|identify|model build` run on recordings.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rgbd_people/config/fwd.h"
#include "rgbd_people/pipeline/reid_longterm.h"
#include "rgbd_people/pose/forest.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::reid {

/// Person views of a recording: every frame's ground-truth persons with a tracker skeleton, their mask
/// from the person-id image; person = sequence = the truth id. With `forest`, the skeletons are
/// estimated by the project's skeletal tracker (config.skeleton) on each person's mask instead (every
/// person with a mask). `view` sees each one (the images are valid during the call). Returns the number
/// of views. Throws Error(folder, ...) for a folder that is not a recording, a recording without ground
/// truth, skeletons or person masks, or a person mask of the wrong type or size.
std::size_t recordingViews(const std::string& folder, const std::function<void(const PersonView&)>& view,
                           const Config& config, const std::optional<pose::BodyPartForest>& forest);

/// Signatures of every usable view (usableView with `filter`) of a recording, per extractor, with the
/// extraction times.
struct RecordingSignatures {
  std::vector<std::vector<Signature>> sigs;  ///< [extractor]
  std::vector<std::vector<double>> ms;       ///< [extractor], ms per view
  std::size_t views = 0, usable = 0;
};
/// Throws Error(folder, ...) as recordingViews does, or when no view is usable.
RecordingSignatures recordingSignatures(const std::string& folder, const std::vector<std::unique_ptr<Extractor>>& extractors,
                                        const ReidOptions& filter, const Config& config,
                                        const std::optional<pose::BodyPartForest>& forest);

/// The long-term samples of a recording's person views (longTermSample, clouds voxel-gridded at half
/// reid_longterm.model_voxel_m, faces searched with config.reid_face); a probe's sequences are numbered
/// apart from a gallery's (-1 - person).
std::vector<LongTermSample> longTermRecordingSamples(const std::string& folder, const Config& config,
                                                     const std::optional<pose::BodyPartForest>& forest, bool probe);

}  // namespace rgbd_people::reid
