// Long-term body models as files (thesis 4.2.3: "models can be saved, loaded and viewed";
// docs/reid-longterm.md): the model of reid/longterm.h written and read through the PCD / PLY codecs
// of io/. Here, above both rooms, so that re-identification never includes io/.
#pragma once

#include <string>

#include "rgbd_people/reid/longterm.h"

namespace rgbd_people::reid {

/// Saves a model as PCD (path ending .pcd: FIELDS x y z rgba label, binary; io/pcd.h) or PLY (.ply:
/// float x y z, uchar red green blue, uint label, binary little-endian; io/ply.h): the label is the
/// link, the colour the link's (bodyLinkColor), and a header comment "rgbd_people body_model
/// joints <kinect20|nite15> links <n>" records the joint set. Any PCD / PLY viewer shows the parts.
/// Throws Error(path, ...) for another extension, an empty model, mismatched sizes or labels out of
/// range.
void saveBodyModel(const std::string& path, const BodyModel& model);

/// Loads a model saved by saveBodyModel (.pcd or .ply). Throws Error(path, "...") with one line for a
/// missing, truncated or invalid file, a file without the body-model comment or a label field,
/// labels outside the joint set's links, or no finite point. Non-finite points are dropped.
BodyModel loadBodyModel(const std::string& path);

}  // namespace rgbd_people::reid
