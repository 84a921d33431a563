// Helpers shared by the test executables.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include <opencv2/core/mat.hpp>

namespace rgbd_people::test {

/// Absolute path of ../shared/data/<relative>.
std::string sharedData(const std::string& relative);
/// True when ../shared/data/<relative> exists.
bool haveSharedData(const std::string& relative);
/// A fresh empty folder for one test under the build tree, named after the running test.
std::string tempDir();
/// Path of a file in the source tree.
std::string sourcePath(const std::string& relative);
/// The message of the rgbd_people::Error that `f` throws, or "" when it throws none.
std::string errorOf(const std::function<void()>& f);
/// Newline characters in `s`.
int lineCount(const std::string& s);
/// Writes `text` to `path` (binary), making its folder.
void writeText(const std::string& path, const std::string& text);
/// The bytes of the file at `path` ("" when it cannot be read).
std::string readText(const std::string& path);
/// Same size, type and bytes.
bool sameBytes(const cv::Mat& a, const cv::Mat& b);
/// PCL's people SVM in ../shared/data.
inline constexpr const char* kPclSvm = "pcl-people-svm/trainedLinearSVMForPeopleDetectionWithHOG.yaml";

}  // namespace rgbd_people::test

/// Skips the current test with a clear message when ../shared/data/<relative> is absent.
#define RGBDP_REQUIRE_SHARED(relative)                                                      \
  do {                                                                                      \
    if (!::rgbd_people::test::haveSharedData(relative))                                     \
      GTEST_SKIP() << "../shared/data/" << (relative) << " is absent (a fresh clone has no " \
                   << "../shared): skipping this real-data test";                           \
  } while (0)
