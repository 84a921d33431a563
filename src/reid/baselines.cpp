// Placeholder until its owner lands it (issue 8 work in progress): no method yet.
#include "factories.h"

namespace rgbd_people::reid::detail {
std::unique_ptr<Extractor> makeBaselineExtractor(const ReidOptions&) { return nullptr; }
}  // namespace rgbd_people::reid::detail
