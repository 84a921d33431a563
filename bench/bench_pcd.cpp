// Reading a real 640x480 Kinect PCD frame: the project's reader against PCL's pcl::io::loadPCDFile,
// in the same process, on the same file. Prints the median of each and the ratio.
//
//   build/bench/bench_pcd [FILE.pcd] [--benchmark_repetitions=N]
// Default file: ../shared/data/pcl-five-people/five_people.pcd (binary_compressed, 640x480 XYZRGBA).
#include <benchmark/benchmark.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "rgbd_people/io/options.h"
#include "rgbd_people/io/pcd.h"

namespace {

std::string g_file = std::string(RGBDP_SHARED_DATA) + "/pcl-five-people/five_people.pcd";

void BM_Ours_ReadPcdToFrame(benchmark::State& state) {
  for (auto _ : state) {
    rgbd_people::SourceOptions options;
    options.intrinsics = rgbd_people::Intrinsics::kinectV1();  // PCL estimates none either
    rgbd_people::Frame f = rgbd_people::pcdToFrame(rgbd_people::readPcdFile(g_file), options);
    benchmark::DoNotOptimize(f.points.data);
  }
}

void BM_Pcl_LoadPcdFile(benchmark::State& state) {
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    if (pcl::io::loadPCDFile(g_file, cloud) != 0) state.SkipWithError("PCL cannot read the file");
    benchmark::DoNotOptimize(cloud.points.data());
  }
}

// Streaming use (a recording played back): one reader object, buffers reused between frames.
void BM_Ours_PcdSourceStream(benchmark::State& state) {
  rgbd_people::SourceOptions options;
  options.intrinsics = rgbd_people::Intrinsics::kinectV1();
  rgbd_people::PcdSource source(g_file, options);
  rgbd_people::Frame f;
  for (auto _ : state) {
    source.seek(0);
    source.next(f);
    benchmark::DoNotOptimize(f.points.data);
  }
}

void BM_Pcl_LoadPcdFileStream(benchmark::State& state) {
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  pcl::PCDReader reader;
  for (auto _ : state) {
    if (reader.read(g_file, cloud) != 0) state.SkipWithError("PCL cannot read the file");
    benchmark::DoNotOptimize(cloud.points.data());
  }
}

BENCHMARK(BM_Ours_PcdSourceStream)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_Pcl_LoadPcdFileStream)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_Ours_ReadPcdToFrame)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_Pcl_LoadPcdFile)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

// Collects the medians to print the ratio at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.aggregate_name == "median") medians_[r.run_name.function_name] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    ratio("stream (reader reused)", "BM_Ours_PcdSourceStream", "BM_Pcl_LoadPcdFileStream");
    ratio("one file (fresh reader)", "BM_Ours_ReadPcdToFrame", "BM_Pcl_LoadPcdFile");
  }
  void ratio(const char* what, const char* ours_name, const char* pcl_name) {
    const auto ours = medians_.find(ours_name), pcl = medians_.find(pcl_name);
    if (ours != medians_.end() && pcl != medians_.end() && ours->second > 0)
      std::printf("%s: median ours %.2f ms, PCL %.2f ms, speedup %.2fx (%s)\n", what, ours->second, pcl->second,
                  pcl->second / ours->second, g_file.c_str());
  }

 private:
  std::map<std::string, double> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && argv[i][0] != '-') g_file = argv[i];
    else args.push_back(argv[i]);
  }
  if (!std::filesystem::exists(g_file)) {
    std::fprintf(stderr, "bench_pcd: %s: no such file (pass a .pcd file)\n", g_file.c_str());
    return 1;
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
