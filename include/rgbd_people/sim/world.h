// The synthetic world in motion: runs a Scenario frame by frame through the Kinect sensor model and
// assembles the exact ground truth of every frame (docs/simulator.md).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <type_traits>

#include "rgbd_people/io/frame_source.h"
#include "rgbd_people/io/options.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/options.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/sensor.h"

namespace rgbd_people::sim {

/// A person of the world: identity, body and clothes.
struct WorldPerson {
  int id = 0;
  BodyShape shape;
  Clothing clothing;
};

/// Where a person is and what it does at time t: the script turned into a timeline.
class PersonAnimator {
 public:
  /// `idle_seed` varies the idle sway. Throws Error for an invalid script.
  PersonAnimator(const PersonScript& script, const BodyShape& shape, double scenario_duration, unsigned idle_seed,
                 std::uint64_t action_seed);
  bool present(double t) const { return t >= enter_ && t <= exit_; }
  BodyPose at(double t) const;
  /// The scripted actions with their times (s).
  struct TimedAction {
    std::string label;
    double start = 0, end = 0;
  };
  const std::vector<TimedAction>& actions() const { return actions_; }

 private:
  struct Segment;
  std::vector<std::shared_ptr<const Segment>> segments_;
  std::vector<TimedAction> actions_;
  BodyShape shape_;
  double enter_ = 0, exit_ = 0;
  unsigned idle_seed_ = 0;
};

/// One generated frame.
struct WorldFrame {
  SimulatedFrame sensor;  ///< the sensor's frame and the true images (depth, person ids, part labels)
  FrameTruth truth;       ///< per-person ground truth (persons with at least one visible pixel)
  Pose robot_pose = Pose::Identity();  ///< true T_world_base
};

/// What the world uses of a configuration: the readers' Kinect defaults (intrinsics, disparity model),
/// the sensor, mount and odometry, and the simulated skeletal tracker. Any configuration with those
/// three sections converts to it (a Config does: `World(scenario, config, seed)`).
struct WorldOptions {
  IoOptions io;
  SensorOptions sensor;
  SimSkeletonOptions sim_skeleton;

  WorldOptions() = default;
  template <class C, class = std::enable_if_t<!std::is_same_v<std::decay_t<C>, WorldOptions>,
                                              decltype(void(std::declval<const C&>().sim_skeleton))>>
  WorldOptions(const C& config)  // NOLINT(google-explicit-constructor): a Config is a WorldOptions
      : io(config.io), sensor(config.sensor), sim_skeleton(config.sim_skeleton) {}
};

/// A person is listed as occluded when less than this fraction of its in-image pixels is visible
/// (documented in docs/simulator.md).
constexpr double kOccludedBelow = 0.95;

/// Runs a scenario. Deterministic: the same scenario, configuration and seed give the same frames.
/// The seed draws the bodies (per body id), clothes (per body id and outfit), the sensor's and the
/// skeletal tracker's noise; `config.sensor.seed` is replaced by one derived from it.
class World {
 public:
  /// `frames` = 0: the scenario's duration at the sensor frame rate. Scenario sensor overrides are
  /// applied over `config`. Throws Error for an invalid scenario, room or configuration.
  World(Scenario scenario, const WorldOptions& config = {}, std::uint64_t seed = 1, std::size_t frames = 0);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const Scenario& scenario() const { return scenario_; }
  const Scene& scene() const { return scene_; }
  const WorldOptions& config() const { return config_; }
  const std::vector<WorldPerson>& people() const { return people_; }
  const Intrinsics& intrinsics() const;
  std::size_t frameCount() const { return frames_; }
  double frameRate() const { return config_.sensor.frame_rate; }
  std::size_t nextIndex() const { return next_; }

  /// The true robot pose T_world_base at time t.
  Pose robotPose(double t) const;

  /// Generates the next frame into `out` (buffers reused); false after the last frame.
  bool next(WorldFrame& out);
  /// Restarts from frame 0 (same frames again).
  void rewind();

  /// Frames in which at least one person's body centre (1 m above the floor point below the hip) lies
  /// in the camera's view within sensor.max_range: from the scripts and the robot's path only, without
  /// rendering (what `simulate --list` reports; occlusion is not considered).
  std::size_t framesWithPeopleInView() const;
  /// The scripted actions as frame ranges (the frames inside [start, end] of each action).
  std::vector<ActionTruth> actions() const;
  /// A recording header for this world (intrinsics, frame count, has_groundtruth, seed, scenario).
  RecordingInfo recordingInfo() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Scenario scenario_;
  WorldOptions config_;
  std::uint64_t seed_;
  Scene scene_;
  std::vector<WorldPerson> people_;
  std::size_t frames_ = 0, next_ = 0;
};

/// The world as a FrameSource (in-memory, no files): frames of `World::next`, with the ground truth
/// of the last frame at hand.
class WorldSource : public FrameSource {
 public:
  WorldSource(Scenario scenario, const WorldOptions& config = {}, std::uint64_t seed = 1, std::size_t frames = 0);
  std::string name() const override { return "simulated:" + world_.scenario().name; }
  std::optional<std::size_t> frameCount() const override { return world_.frameCount(); }
  bool next(Frame& frame) override;
  bool seekable() const override { return true; }
  /// Seeking regenerates from the start (frames depend on the sensor's random state).
  void seek(std::size_t index) override;

  World& world() { return world_; }
  /// The last generated frame with its ground truth.
  const WorldFrame& last() const { return last_; }

 private:
  World world_;
  WorldFrame last_;
};

/// Writes `frames` of a world (all when 0) as a recording folder with ground truth, person masks,
/// part labels and actions. `progress(done, total)` is called after each frame (may be empty); it may
/// throw to stop, and then nothing is left at `folder` (an existing recording there is kept).
/// `replace_other`: see RecordingWriter.
void writeWorldRecording(World& world, const std::string& folder,
                         const std::function<void(std::size_t, std::size_t)>& progress = {},
                         bool replace_other = false);

}  // namespace rgbd_people::sim
