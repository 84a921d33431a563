// openFrameSource: decides from a path which reader applies.
#include <algorithm>
#include <filesystem>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/options.h"
#include "rgbd_people/io/disparity_pgm.h"
#include "rgbd_people/io/frame_source.h"
#include "rgbd_people/io/image_pairs.h"
#include "rgbd_people/io/pcd.h"
#include "rgbd_people/io/recording.h"

namespace fs = std::filesystem;

namespace rgbd_people {

namespace {

std::string lowerExtension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

bool folderHas(const fs::path& dir, const std::string& ext) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file() && lowerExtension(entry.path()) == ext) return true;
  return false;
}

bool folderHasImages(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string e = lowerExtension(entry.path());
    if (entry.is_regular_file() && (e == ".png" || e == ".tif" || e == ".tiff" || e == ".jpg" || e == ".jpeg"))
      return true;
    if (entry.is_directory()) {
      const std::string n = entry.path().filename().string();
      if (n == "depth" || n == "rgb" || n == "color" || n == "colour") return true;
    }
  }
  return false;
}

BagOpener& bagOpener() {
  static BagOpener opener = nullptr;
  return opener;
}

}  // namespace

void setBagOpener(BagOpener opener) { bagOpener() = opener; }

std::unique_ptr<FrameSource> openFrameSource(const std::string& path) { return openFrameSource(path, SourceOptions()); }

std::unique_ptr<FrameSource> openFrameSource(const std::string& path, const SourceOptions& options) {
  std::error_code ec;
  const fs::path p(path);
  if (!fs::exists(p, ec)) throw Error(path, "no such file or folder");
  if (fs::is_regular_file(p, ec)) {
    const std::string e = lowerExtension(p);
    if (e == ".pcd") return std::make_unique<PcdSource>(path, options);
    if (e == ".pgm") return std::make_unique<DisparityPgmSource>(path, options);
    if (e == ".bag") {
      if (!bagOpener())
        throw Error(path, "ROS bag support is not built (install ROS 1 with scripts/setup.sh and rebuild; docs/ros.md)");
      return bagOpener()(path, options);
    }
    if (p.filename() == "recording.yaml") return std::make_unique<RecordingSource>(p.parent_path().string());
    throw Error(path, "unknown input kind (expected a .pcd, .pgm or .bag file, a recording folder or an image-pair folder)");
  }
  if (!fs::is_directory(p, ec)) throw Error(path, "neither a file nor a folder");
  if (isRecording(path)) return std::make_unique<RecordingSource>(path);
  if (folderHas(p, ".pcd")) return std::make_unique<PcdSource>(path, options);
  if (folderHas(p, ".pgm")) return std::make_unique<DisparityPgmSource>(path, options);
  if (folderHasImages(p) || !options.associations_file.empty()) return std::make_unique<ImagePairSource>(path, options);
  if (fs::is_empty(p, ec)) throw Error(path, "empty folder");
  throw Error(path, "folder holds no recording.yaml, .pcd, .pgm or image files");
}

}  // namespace rgbd_people
