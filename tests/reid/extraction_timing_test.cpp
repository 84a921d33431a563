// Per-frame extraction time of every method of this build (thesis Table 4.1, "Extraction"), on one
// core: a textured person-like cylinder (0.25 m radius, 1.7 m tall, axis at 2.5 m, joints 0.1 m
// behind its front) in a VGA frame, all 20 Kinect joints tracked (3D methods: NHF, as the thesis's 3D
// rows). Wall time (median, min) and the thread's CPU time (median: insensitive to other processes). Disabled by default (timing, not a
// check); run with --gtest_also_run_disabled_tests --gtest_filter='*ExtractionTiming*'.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>

#include <opencv2/core/utility.hpp>

#include "rgbd_people/reid/options.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/signature.h"
#include "synthetic_person.h"

namespace rgbd_people::reid {
namespace {

TEST(ExtractionTiming, DISABLED_PerFrameOnOneCore) {
  cv::setNumThreads(1);
  const double z = 2.5;
  const PersonView v = test::cylinderPerson(
      640, 480, z, [z](const Eigen::Vector3d& p) { return test::stripedColour(p, z); }, 0.25, z - 0.25 + 0.1);
  for (const std::string& name : methodNames()) {
    ReidOptions o;
    o.method = name;
    const bool is3d = name == "pfh" || name == "pfhrgb" || name == "fpfh" || name == "shot" || name == "shotrgb";
    o.no_hands_feet = is3d;
    std::unique_ptr<Extractor> e;
    try {
      e = makeExtractor(o);
    } catch (const Error& err) {
      std::printf("%-15s not available: %s\n", name.c_str(), err.what());
      continue;
    }
    std::vector<double> ms, cpu;
    Signature s;
    for (int k = 0; k < (is3d ? 5 : 15); ++k) {
      timespec c0{}, c1{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
      const auto t0 = std::chrono::steady_clock::now();
      s = e->compute(v);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
      cpu.push_back((double(c1.tv_sec - c0.tv_sec) * 1e3 + double(c1.tv_nsec - c0.tv_nsec) * 1e-6));
    }
    std::sort(ms.begin(), ms.end());
    std::sort(cpu.begin(), cpu.end());
    std::printf("%-15s wall median %8.2f ms  min %8.2f ms  cpu median %8.2f ms  rows %3d valid %3d\n", name.c_str(),
                ms[ms.size() / 2], ms[0], cpu[cpu.size() / 2], s.rows.rows,
                int(std::count(s.valid.begin(), s.valid.end(), 1)));
  }
}

}  // namespace
}  // namespace rgbd_people::reid
