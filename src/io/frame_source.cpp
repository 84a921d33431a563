#include "rgbd_people/io/frame_source.h"

#include "rgbd_people/core/error.h"

namespace rgbd_people {

void FrameSource::seek(std::size_t index) {
  throw Error(name(), "this source cannot seek (asked for frame " + std::to_string(index) + ")");
}

}  // namespace rgbd_people
