#include "support/test_support.h"

#include "rgbd_people/core/error.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace rgbd_people::test {

std::string sharedData(const std::string& relative) { return std::string(RGBDP_SHARED_DATA) + "/" + relative; }

bool haveSharedData(const std::string& relative) { return fs::exists(sharedData(relative)); }

int lineCount(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

void writeText(const std::string& path, const std::string& text) {
  if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(cv::Mat(a != b).reshape(1)) == 0;
}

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
