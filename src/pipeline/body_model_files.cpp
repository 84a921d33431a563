// Long-term re-identification: body models as PCD / PLY files with their part labels (thesis 4.2.3,
// Figs. 4.10-4.11: "models can be saved, loaded and viewed").
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/pcd.h"
#include "rgbd_people/io/ply.h"
#include "rgbd_people/pipeline/body_model_files.h"
#include "rgbd_people/reid/longterm.h"

namespace rgbd_people::reid {
namespace {

constexpr const char* kCommentHead = "rgbd_people body_model joints";

enum class Kind { Pcd, Ply };

Kind kindOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".pcd") return Kind::Pcd;
  if (ext == ".ply") return Kind::Ply;
  throw Error(path, "a body model file must end in .pcd or .ply");
}

std::string modelComment(JointSet set) {
  return std::string(kCommentHead) + " " + toString(set) + " links " + std::to_string(bodyLinks(set).size());
}

// The joint set of a body-model comment; throws when there is none or it is malformed.
JointSet setOfComments(const std::vector<std::string>& comments, const std::string& path) {
  for (const std::string& c : comments) {
    if (c.rfind(kCommentHead, 0) != 0) continue;
    std::istringstream in(c.substr(std::string(kCommentHead).size()));
    std::string name, word;
    std::size_t links = 0;
    in >> name >> word >> links;
    JointSet set;
    if (name == "kinect20") set = JointSet::Kinect20;
    else if (name == "nite15") set = JointSet::Nite15;
    else throw Error(path, "body-model comment names an unknown joint set '" + name + "' (kinect20 or nite15)");
    if (word != "links" || links != bodyLinks(set).size())
      throw Error(path, "body-model comment '" + c + "' does not give the " + std::to_string(bodyLinks(set).size()) +
                            " links of " + name);
    return set;
  }
  throw Error(path, "not a body model: no '# " + std::string(kCommentHead) + " ...' comment in the header");
}

}  // namespace

void saveBodyModel(const std::string& path, const BodyModel& model) {
  const Kind kind = kindOf(path);
  if (model.points.empty()) throw Error(path, "cannot save an empty body model");
  if (model.labels.size() != model.points.size())
    throw Error(path, "cannot save a body model with " + std::to_string(model.points.size()) + " points and " +
                          std::to_string(model.labels.size()) + " labels");
  const int links = int(bodyLinks(model.set).size());
  PointCloudXYZRGB cloud;
  cloud.xyz = model.points;
  for (int l : model.labels) {
    if (l < 0 || l >= links)
      throw Error(path, "label " + std::to_string(l) + " is not a link of " + toString(model.set) + " (0-" +
                            std::to_string(links - 1) + ")");
    cloud.label.push_back(static_cast<std::uint32_t>(l));
    cloud.bgr.push_back(bodyLinkColor(model.set, l));
  }
  const std::vector<std::string> comments = {modelComment(model.set)};
  if (kind == Kind::Pcd) {
    PcdCloud pcd;
    pcd.source = path;
    pcd.width = int(cloud.xyz.size());
    pcd.height = 1;
    pcd.cloud = std::move(cloud);
    pcd.comments = comments;
    writePcd(path, pcd, PcdEncoding::Binary);
  } else {
    PlyCloud ply;
    ply.source = path;
    ply.cloud = std::move(cloud);
    ply.comments = comments;
    writePly(path, ply, PlyEncoding::BinaryLittleEndian);
  }
}

BodyModel loadBodyModel(const std::string& path) {
  const Kind kind = kindOf(path);
  PointCloudXYZRGB cloud;
  std::vector<std::string> comments;
  if (kind == Kind::Pcd) {
    PcdCloud pcd = readPcdFile(path);
    cloud = std::move(pcd.cloud);
    comments = std::move(pcd.comments);
  } else {
    PlyCloud ply = readPlyFile(path);
    cloud = std::move(ply.cloud);
    comments = std::move(ply.comments);
  }
  BodyModel m;
  m.set = setOfComments(comments, path);
  if (cloud.label.empty()) throw Error(path, "not a body model: the points have no label field");
  const std::size_t links = bodyLinks(m.set).size();
  for (std::size_t i = 0; i < cloud.xyz.size(); ++i) {
    if (cloud.label[i] >= links)
      throw Error(path, "point " + std::to_string(i) + ": label " + std::to_string(cloud.label[i]) + " is not a link of " +
                            toString(m.set) + " (0-" + std::to_string(links - 1) + ")");
    if (!cloud.xyz[i].allFinite()) continue;
    m.points.push_back(cloud.xyz[i]);
    m.labels.push_back(int(cloud.label[i]));
  }
  if (m.points.empty()) throw Error(path, "the body model has no finite point");
  return m;
}

}  // namespace rgbd_people::reid
