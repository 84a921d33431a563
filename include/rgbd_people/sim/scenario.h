// Scenarios of the synthetic world: a room, a robot motion and people with scripts
// (docs/simulator.md, "Scenario files"). A scenario is plain data; sim/world.h runs it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/sim/scene.h"

namespace rgbd_people::sim {

/// One step of a person's script. Steps run one after the other from where the previous one ended.
struct ScriptStep {
  enum class Kind { Walk, Run, Stand, Turn, Action };
  Kind kind = Kind::Stand;
  std::vector<Eigen::Vector2d> to;  ///< Walk/Run: waypoints (world x, y) after the current position
  double speed = 0.0;               ///< Walk/Run: m/s; 0 = the default (1.3 walking, 3.0 running)
  double duration = 0.0;            ///< Stand/Turn: seconds
  double rate = 0.0;                ///< Turn: rad/s, positive counter-clockwise seen from above
  double face = std::numeric_limits<double>::quiet_NaN();  ///< Stand: heading (rad) to face, NaN = keep
  std::string action;               ///< Action: one of actionNames()
};

/// A person: who (body and clothes come from the seeds), where it starts and what it does.
struct PersonScript {
  int id = 1;                        ///< person id (> 0), unique in the scenario
  std::optional<double> height;      ///< stature (m); default drawn from the body seed
  std::optional<bool> female;        ///< default drawn from the body seed
  /// Identity: the body is drawn from (world seed, body) so the same person comes back in another
  /// scenario run with the same seed (re-identification sessions). 0 = use the id.
  std::uint64_t body = 0;
  Eigen::Vector2d start{0, 0};       ///< floor position (world x, y) at the start
  double start_heading = 0.0;        ///< rad, 0 faces world +x
  double enter = 0.0;                ///< s: absent (not rendered, no ground truth) before
  double exit = std::numeric_limits<double>::infinity();  ///< s: absent after
  bool leave = false;                ///< absent once the script has ended (walked out of the scene)
  bool loop = false;                 ///< repeat the script until the scenario ends
  std::vector<ScriptStep> steps;
};

/// The robot carrying the camera: still, translating, rotating or on an arc (thesis 3.9.1, KTP).
struct RobotScript {
  enum class Motion { Still, Translation, Rotation, Arc };
  Motion motion = Motion::Still;
  Eigen::Vector2d start{0, 0};   ///< base position on the floor at t = 0
  double start_heading = 0.0;    ///< rad
  double speed = 0.15;           ///< Translation/Arc forward speed, m/s (KTP: 0.15 m/s)
  double turn_rate = 0.11;       ///< Rotation/Arc yaw rate, rad/s (KTP: 0.11 rad/s)
  /// Rotation: the robot turns back and forth between start_heading +- amplitude (rad) at turn_rate.
  double amplitude = 0.5;
};

/// A whole scenario.
struct Scenario {
  std::string name;
  std::string description;
  std::string room = "lab";          ///< built-in room name or room file path
  std::optional<Light> light;        ///< overrides the room's light ("another day")
  double duration = 20.0;            ///< s
  int outfit = 0;                    ///< clothing set: another number = everybody changed clothes
  /// Draw faces on the heads (Clothing::face; the long-term re-identification suites' face baseline).
  /// With faces on, a person keeps the skin, hair and hair style of outfit 0 in every outfit (a change
  /// of clothes leaves the face alone); off, every outfit draws them anew.
  bool faces = false;
  JointSet skeleton = JointSet::Kinect20;  ///< joint set of the ground-truth skeletons
  /// Near-infrared reflectivity of the floor (Material::ir_reflectivity): 0 = the floor returns no
  /// depth (a shiny floor at a shallow angle, a dark carpet; issue 27), 1 = the room's floor.
  double floor_reflectivity = 1.0;
  /// sensor.* parameter overrides ("mount_height" -> "1.2"), applied over the configuration.
  std::vector<std::pair<std::string, std::string>> sensor;
  RobotScript robot;
  std::vector<PersonScript> people;
  /// Actions of the scenario as (person id, step index) are derived by the world; nothing to set here.

  /// Throws Error(name, ...) for duplicate or non-positive ids, non-finite values, empty walks,
  /// unknown actions, non-positive durations or a non-positive scenario duration.
  void validate() const;
};

/// Parses a scenario from YAML text; `source` names it in errors. A relative `room:` path is
/// resolved against `base_dir`.
Scenario parseScenario(const std::string& yaml, const std::string& source, const std::string& base_dir = "");
/// Loads a scenario file; throws Error(path, ...) when it is missing or invalid.
Scenario loadScenario(const std::string& path);
/// The scenario as YAML (parseScenario(scenarioToYaml(s)) == s up to number formatting).
std::string scenarioToYaml(const Scenario& scenario);

/// Built-in scenario names with a one-line description each.
std::vector<std::pair<std::string, std::string>> builtinScenarios();
/// A built-in scenario; `seed` draws the random parts (random walks). `people` > 0 changes the
/// number of people of the scenarios where it is free (random-walk, group, reid-*, actions);
/// throws Error for an unknown name (the message lists the names) or a count it cannot use.
Scenario builtinScenario(const std::string& name, std::uint64_t seed = 1, int people = 0);
/// A built-in scenario by name, or a scenario file when `name_or_path` ends in ".yaml"/".yml".
Scenario scenario(const std::string& name_or_path, std::uint64_t seed = 1, int people = 0);

}  // namespace rgbd_people::sim
