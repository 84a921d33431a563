// Placeholder until its owner lands it (issue 8 work in progress): no method yet.
#include "../reid/factories.h"

namespace rgbd_people::reid::detail {
std::unique_ptr<Extractor> make3dExtractor(const ReidOptions&) { return nullptr; }
}  // namespace rgbd_people::reid::detail
