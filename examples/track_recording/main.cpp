// Detect and track the people of a recording (or of any input the library reads: PCD files, image
// pairs, Freiburg disparity PGMs) and print one line per validated track and frame:
//   frame <index> t <stamp s> track <id> x <m> y <m> z <m> (world frame, z up)
// Usage: track_recording INPUT [--set section.key=value ...]
#include <cstdio>
#include <exception>
#include <string>

#include "rgbd_people/rgbd_people.h"

int main(int argc, char** argv) {
  using namespace rgbd_people;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s INPUT [--set section.key=value ...]\n", argv[0]);
    return 2;
  }
  try {
    Config config;  // the defaults of docs/parameters.md
    for (int i = 2; i + 1 < argc; i += 2)
      if (std::string(argv[i]) == "--set") setParameter(config, argv[i + 1]);
    validate(config);

    SourceOptions source_options;
    source_options.io = config.io;
    std::unique_ptr<FrameSource> source = openFrameSource(argv[1], source_options);
    track::TrackingPipeline pipeline(config);  // detection, world frame, tracking (thesis 3.3-3.7)

    Frame frame;
    std::size_t frames = 0, lines = 0;
    while (source->next(frame)) {
      const track::PipelineResult result = pipeline.process(frame);
      for (const Track& t : result.tracks.tracks) {
        if (t.state != TrackState::Validated) continue;
        std::printf("frame %lld t %.3f track %d x %.3f y %.3f z %.3f\n", static_cast<long long>(frame.index),
                    frame.stamp, t.id, t.world_xyz.x(), t.world_xyz.y(), t.world_xyz.z());
        ++lines;
      }
      ++frames;
    }
    std::fprintf(stderr, "%zu frames, %zu track positions\n", frames, lines);
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "track_recording: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "track_recording: internal error: %s\n", e.what());
    return 3;
  }
}
