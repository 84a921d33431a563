// reid::makeExtractor and reid::methodNames: the one list of re-identification methods.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "factories.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/options.h"

namespace rgbd_people::reid {

std::vector<std::string> methodNames() {
  std::vector<std::string> names{"sift", "opponent-sift", "surf", "orb", "brisk", "akaze", "brief", "freak"};
#if RGBDP_HAVE_PCL_REID
  for (const char* n : {"pfh", "pfhrgb", "fpfh", "shot", "shotrgb"}) names.emplace_back(n);
#endif
  for (const char* n : {"global-hist", "local-hist", "sift-keypoints"}) names.emplace_back(n);
  return names;
}

namespace {

// ReidOptions::sides "viewer": the method's extractor on the view with viewerSides(skeleton).
class ViewerSidesExtractor : public Extractor {
 public:
  explicit ViewerSidesExtractor(std::unique_ptr<Extractor> inner) : inner_(std::move(inner)) {}
  const std::string& name() const override { return inner_->name(); }
  Metric metric() const override { return inner_->metric(); }
  bool perJoint() const override { return inner_->perJoint(); }
  int dims() const override { return inner_->dims(); }
  Signature compute(const PersonView& view) const override {
    if (!facesAway(view.skeleton)) return inner_->compute(view);
    PersonView mirrored = view;  // images shared, not copied
    mirrored.skeleton = viewerSides(view.skeleton);
    return inner_->compute(mirrored);
  }

 private:
  std::unique_ptr<Extractor> inner_;
};

}  // namespace

std::unique_ptr<Extractor> makeExtractor(const ReidOptions& options) {
  options.validate();
  std::unique_ptr<Extractor> e;
  if (!e) e = detail::make2dExtractor(options);
  if (!e) e = detail::makeSurfExtractor(options);
  if (!e) e = detail::makeBaselineExtractor(options);
#if RGBDP_HAVE_PCL_REID
  if (!e) e = detail::make3dExtractor(options);
#endif
  if (e && options.sides == JointSides::Viewer) return std::make_unique<ViewerSidesExtractor>(std::move(e));
  if (e) return e;
  std::string list;
  for (const auto& n : methodNames()) list += (list.empty() ? "" : " ") + n;
  throw Error("reid", "method: '" + options.method + "' is not available in this build (available: " + list + ")");
}

}  // namespace rgbd_people::reid
