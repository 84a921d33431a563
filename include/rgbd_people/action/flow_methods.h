// The three flow-descriptor methods of the thesis's comparison (5.2.1-5.2.2, Fig. 5.6): one flow
// between two person clouds, the outlier steps applied three ways, the grid descriptor of each.
// Used by the synthetic suite and by recordings (docs/actions.md, "3D motion flow").
#pragma once

#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

#include "rgbd_people/action/cloud.h"
#include "rgbd_people/action/options.h"

namespace rgbd_people::action {

/// "sumflow" (SUMFLOW after the full outlier rejection, Fig. 5.6 c), "sumflow-raw" (SUMFLOW of the
/// reciprocal matches, no step 4, Fig. 5.6 b), "meanflow" (MEANFLOW after the speed threshold, no
/// isolated-point step, Fig. 5.6 a).
const std::vector<std::string>& flowMethods();
bool isFlowMethod(const std::string& name);

/// One frame's descriptor row (1 x 3 * cubes, CV_32F) for each flow method.
struct FlowRows {
  cv::Mat sumflow, sumflow_raw, meanflow;
  /// The row of a method of flowMethods(); throws Error("action", ...) for another name.
  const cv::Mat& of(const std::string& method) const;
};

/// The flow from `source` (t-1) to `target` (t) computed once (reciprocal matches), the outlier steps
/// applied per method, and the grid descriptors on a grid centred on the target cloud's centroid
/// (an empty target: an all-zero row) scaled with `person_height`. Throws what computeMotionFlow and
/// flowDescriptor throw.
FlowRows flowRows(const ColoredCloud& source, const ColoredCloud& target, double person_height,
                  const ActionOptions& options);

}  // namespace rgbd_people::action
