// SUMFLOW / MEANFLOW grid descriptors (thesis 5.2.2; docs/actions.md, "3D motion flow").
#include "rgbd_people/action/flow_descriptor.h"

#include <cmath>
#include <vector>

#include "rgbd_people/core/error.h"

namespace rgbd_people::action {

FlowDescriptorKind flowDescriptorKind(const std::string& name) {
  if (name == "sumflow") return FlowDescriptorKind::SumFlow;
  if (name == "meanflow") return FlowDescriptorKind::MeanFlow;
  throw Error("flow descriptor", "unknown descriptor '" + name + "' (descriptors: sumflow, meanflow)");
}

int gridCube(const Eigen::Vector3f& p, const Eigen::Vector3f& centre, double person_height,
             const ActionOptions& o) {
  const double s = person_height / o.grid_reference_height;
  const double fx = (p.x() - centre.x()) / (o.grid_width * s) * o.grid_x + 0.5 * o.grid_x;
  const double fy = (p.y() - centre.y()) / (o.grid_height * s) * o.grid_y + 0.5 * o.grid_y;
  const double fz = (p.z() - centre.z()) / (o.grid_depth * s) * o.grid_z + 0.5 * o.grid_z;
  if (!(fx >= 0 && fy >= 0 && fz >= 0 && fx < o.grid_x && fy < o.grid_y && fz < o.grid_z)) return -1;
  const int ix = int(fx), iy = int(fy), iz = int(fz);
  return (iz * o.grid_y + iy) * o.grid_x + ix;
}

cv::Mat flowDescriptor(const MotionFlow& flow, const Eigen::Vector3f& centre, double person_height,
                       FlowDescriptorKind kind, const ActionOptions& options) {
  options.validate();
  require(centre.allFinite(), "flow descriptor", "grid centre is not finite");
  require(std::isfinite(person_height) && person_height > 0, "flow descriptor", "person height must be > 0");
  require(flow.position.size() == flow.velocity.size(), "flow descriptor", "flow positions and velocities differ in number");
  const int cubes = options.grid_x * options.grid_y * options.grid_z;
  std::vector<double> sum(std::size_t(cubes) * 3, 0.0);
  std::vector<int> count(std::size_t(cubes), 0);
  for (std::size_t i = 0; i < flow.size(); ++i) {
    require(flow.velocity[i].allFinite() && flow.position[i].allFinite(), "flow descriptor",
            "flow vector " + std::to_string(i) + " is not finite");
    const int c = gridCube(flow.position[i], centre, person_height, options);
    if (c < 0) continue;
    for (int k = 0; k < 3; ++k) sum[std::size_t(c) * 3 + std::size_t(k)] += flow.velocity[i][k];
    ++count[std::size_t(c)];
  }
  if (kind == FlowDescriptorKind::MeanFlow)
    for (int c = 0; c < cubes; ++c)
      if (count[std::size_t(c)] > 0)
        for (int k = 0; k < 3; ++k) sum[std::size_t(c) * 3 + std::size_t(k)] /= count[std::size_t(c)];
  double n2 = 0;
  for (double v : sum) n2 += v * v;
  const double inv = n2 > 0 ? 1.0 / std::sqrt(n2) : 0.0;
  cv::Mat out(1, cubes * 3, CV_32F);
  for (int j = 0; j < cubes * 3; ++j) out.at<float>(0, j) = float(sum[std::size_t(j)] * inv);
  return out;
}

}  // namespace rgbd_people::action
