// Test and benchmark harness for the ROS nodes (docs/ros.md, "Tests"): a real rosmaster on a free
// port, node processes with their own environment, and emulated hosts in network namespaces. Used by
// tests/ros and bench_ros; not part of the adapters.
#pragma once
#include <sys/types.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace rgbd_people::ros_harness {

/// The ROS environment every child gets: ROS_MASTER_URI, ROS_IP, ROS_HOME / ROS_LOG_DIR in `home`,
/// PATH with /usr/bin first (Debian's python3 with the ROS modules, not a pyenv one).
struct RosEnv {
  std::string master_uri;
  std::string ip = "127.0.0.1";
  std::string home;
  std::map<std::string, std::string> extra;  ///< more variables (ROS_PACKAGE_PATH, ...)
  std::vector<std::string> variables() const;
};

/// A child process. The destructor stops it (SIGINT, then SIGKILL after 5 s).
class Process {
 public:
  /// Starts `argv` (argv[0] a path) with `env` in its network namespace `netns` (empty: this one;
  /// needs root). Output goes to `log_file`. Throws std::runtime_error when it cannot start.
  Process(std::vector<std::string> argv, const RosEnv& env, const std::string& log_file, const std::string& netns = "");
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  pid_t pid() const { return pid_; }
  bool running();
  /// SIGINT (roscpp unregisters from the master), waits up to `timeout` s, then SIGKILL. Returns the
  /// exit status (-signal when killed).
  int stop(double timeout = 5.0);
  /// SIGKILL at once (a crash: nothing unregistered).
  void kill();
  /// SIGTERM (rosmaster ignores SIGINT when backgrounded).
  int terminate(double timeout = 5.0);

 private:
  int reap(double timeout);
  pid_t pid_ = -1;
  bool done_ = false;
  int status_ = 0;
};

/// A free TCP port on 127.0.0.1 (bound and released: good enough for a test).
int freePort();

/// True when something accepts TCP connections on host:port within `timeout` s.
bool waitForPort(const std::string& host, int port, double timeout);

/// rosmaster --core on host:port (port 0: a free one), ready when the constructor returns. Throws
/// std::runtime_error when rosmaster is missing or does not start within 10 s.
class Master {
 public:
  Master(const std::string& home, const std::string& host = "127.0.0.1", int port = 0, const std::string& netns = "");
  ~Master();
  const std::string& uri() const { return uri_; }
  RosEnv env() const;

 private:
  std::string home_, host_, uri_;
  int port_ = 0;
  std::unique_ptr<Process> process_;
};

/// Network namespaces as hosts on one emulated LAN: a bridge in namespace `hub` and one veth pair
/// per host namespace, addresses 10.<net>.0.1 (hub) and 10.<net>.0.<2+i> (hosts), only inside the
/// namespaces. needsRoot()/available() say whether the machine allows it.
class Lan {
 public:
  static bool available(std::string* why = nullptr);
  Lan(const std::string& prefix, int hosts, int net = 201);
  ~Lan();  ///< deletes the namespaces
  std::string hubNamespace() const { return prefix_ + "hub"; }
  std::string hostNamespace(int i) const { return prefix_ + "h" + std::to_string(i); }
  std::string hubAddress() const;
  std::string hostAddress(int i) const;

 private:
  void removeNamespaces();
  std::string prefix_;
  int hosts_, net_;
};

/// Runs a shell command; returns its exit status. `output` receives stdout+stderr.
int shell(const std::string& command, std::string* output = nullptr);

/// Moves the calling process into network namespace `name` (root). Throws std::runtime_error.
void enterNamespace(const std::string& name);

}  // namespace rgbd_people::ros_harness
