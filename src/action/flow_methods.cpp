// The three flow-descriptor methods of thesis Fig. 5.6 from one flow.
#include "rgbd_people/action/flow_methods.h"

#include <algorithm>

#include "rgbd_people/action/flow_descriptor.h"
#include "rgbd_people/action/motion_flow.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::action {

const std::vector<std::string>& flowMethods() {
  static const std::vector<std::string> m{"sumflow", "sumflow-raw", "meanflow"};
  return m;
}

bool isFlowMethod(const std::string& name) {
  return std::find(flowMethods().begin(), flowMethods().end(), name) != flowMethods().end();
}

const cv::Mat& FlowRows::of(const std::string& method) const {
  if (method == "sumflow") return sumflow;
  if (method == "sumflow-raw") return sumflow_raw;
  if (method == "meanflow") return meanflow;
  throw Error("action", "unknown flow method '" + method + "' (methods: sumflow, sumflow-raw, meanflow)");
}

FlowRows flowRows(const ColoredCloud& source, const ColoredCloud& target, double person_height,
                  const ActionOptions& options) {
  const FlowSteps full{true, true, true}, raw{true, false, false}, mean{true, true, false};
  const Eigen::Vector3f centre = target.empty() ? Eigen::Vector3f(0, 0, 3) : cloudCentroid(target);
  const MotionFlow f_raw = computeMotionFlow(source, target, options, raw);
  const MotionFlow f_full = rejectOutliers(f_raw, options, full);
  const MotionFlow f_mean = rejectOutliers(f_raw, options, mean);
  FlowRows r;
  r.sumflow = flowDescriptor(f_full, centre, person_height, FlowDescriptorKind::SumFlow, options);
  r.sumflow_raw = flowDescriptor(f_raw, centre, person_height, FlowDescriptorKind::SumFlow, options);
  r.meanflow = flowDescriptor(f_mean, centre, person_height, FlowDescriptorKind::MeanFlow, options);
  return r;
}

}  // namespace rgbd_people::action
