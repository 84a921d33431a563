#include "support/test_support.h"

#include "rgbd_people/core/error.h"

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace rgbd_people::test {

std::string sharedData(const std::string& relative) { return std::string(RGBDP_SHARED_DATA) + "/" + relative; }

bool haveSharedData(const std::string& relative) { return fs::exists(sharedData(relative)); }

std::string sourcePath(const std::string& relative) { return std::string(RGBDP_SOURCE_DIR) + "/" + relative; }

std::string tempDir() {
  const char* root = std::getenv("RGBDP_TEST_TMP");
  fs::path base = root ? fs::path(root) : fs::temp_directory_path() / "rgbdp_tests";
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
  for (char& c : name)
    if (c == '/') c = '_';
  fs::path dir = base / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace rgbd_people::test
