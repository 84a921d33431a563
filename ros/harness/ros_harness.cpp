// The ROS test harness: processes, a master, network namespaces.
#include "ros_harness.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace rgbd_people::ros_harness {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

std::vector<std::string> RosEnv::variables() const {
  std::map<std::string, std::string> v;
  for (char** e = environ; *e; ++e) {
    const std::string s(*e);
    const auto eq = s.find('=');
    if (eq != std::string::npos) v[s.substr(0, eq)] = s.substr(eq + 1);
  }
  v.erase("ROS_HOSTNAME");
  v["ROS_MASTER_URI"] = master_uri;
  v["ROS_IP"] = ip;
  if (!home.empty()) {
    v["ROS_HOME"] = home;
    v["ROS_LOG_DIR"] = home + "/log";
  }
  v["PATH"] = "/usr/bin:/bin:/usr/sbin:/sbin:" + (v.count("PATH") ? v["PATH"] : std::string());
  v["PYTHONNOUSERSITE"] = "1";
  v.erase("PYTHONHOME");
  v.erase("PYTHONPATH");
  for (const auto& [k, x] : extra) v[k] = x;
  std::vector<std::string> out;
  for (const auto& [k, x] : v) out.push_back(k + "=" + x);
  return out;
}

void enterNamespace(const std::string& name) {
  const std::string path = "/var/run/netns/" + name;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(path + ": " + std::strerror(errno));
  if (::setns(fd, CLONE_NEWNET) != 0) {
    const std::string err = std::strerror(errno);
    ::close(fd);
    throw std::runtime_error("setns " + name + ": " + err);
  }
  ::close(fd);
}

Process::Process(std::vector<std::string> argv, const RosEnv& env, const std::string& log_file, const std::string& netns) {
  if (argv.empty()) throw std::runtime_error("Process: empty command");
  const std::vector<std::string> vars = env.variables();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    ::setpgid(0, 0);
    // A test that crashes or is killed takes its master and nodes with it.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    const int fd = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    if (!netns.empty()) {
      try {
        enterNamespace(netns);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        ::_exit(126);
      }
    }
    std::vector<char*> a, e;
    for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    for (const std::string& s : vars) e.push_back(const_cast<char*>(s.c_str()));
    e.push_back(nullptr);
    ::execve(a[0], a.data(), e.data());
    std::fprintf(stderr, "exec %s: %s\n", a[0], std::strerror(errno));
    ::_exit(127);
  }
}

Process::~Process() {
  if (!done_) stop();
}

bool Process::running() {
  if (done_) return false;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    done_ = true;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
    return false;
  }
  return true;
}

int Process::reap(double timeout) {
  const auto t0 = Clock::now();
  while (running()) {
    if (since(t0) > timeout) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
      done_ = true;
      status_ = -SIGKILL;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return status_;
}

int Process::stop(double timeout) {
  if (done_) return status_;
  ::kill(pid_, SIGINT);
  return reap(timeout);
}

int Process::terminate(double timeout) {
  if (done_) return status_;
  ::kill(pid_, SIGTERM);
  return reap(timeout);
}

void Process::kill() {
  if (done_) return;
  ::kill(pid_, SIGKILL);
  reap(5.0);
}

int freePort() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(s);
    throw std::runtime_error("freePort: bind failed");
  }
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(s);
  return ntohs(a.sin_port);
}

bool waitForPort(const std::string& host, int port, double timeout) {
  const auto t0 = Clock::now();
  while (since(t0) < timeout) {
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(std::uint16_t(port));
    ::inet_pton(AF_INET, host.c_str(), &a.sin_addr);
    const bool ok = ::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(s);
    if (ok) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

Master::Master(const std::string& home, const std::string& host, int port, const std::string& netns)
    : home_(home), host_(host), port_(port > 0 ? port : freePort()) {
  if (::access("/usr/bin/rosmaster", X_OK) != 0) throw std::runtime_error("/usr/bin/rosmaster not found (install python3-rosmaster)");
  std::filesystem::create_directories(home_ + "/log");
  uri_ = "http://" + host_ + ":" + std::to_string(port_) + "/";
  process_ = std::make_unique<Process>(
      std::vector<std::string>{"/usr/bin/python3", "/usr/bin/rosmaster", "--core", "-p", std::to_string(port_), "-w", "3"}, env(),
      home_ + "/rosmaster.log", netns);
  // A namespace's address is reachable only from inside it: check from there.
  bool ready = false;
  if (netns.empty()) {
    ready = waitForPort(host_, port_, 10.0);
  } else {
    const auto t0 = Clock::now();
    while (!ready && since(t0) < 10.0) {
      ready = shell("ip netns exec " + netns + " bash -c 'exec 3<>/dev/tcp/" + host_ + "/" + std::to_string(port_) + "' 2>/dev/null") == 0;
      if (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  if (!ready) {
    process_->terminate();
    throw std::runtime_error("rosmaster did not start on " + uri_ + " (see " + home_ + "/rosmaster.log)");
  }
}

Master::~Master() {
  if (process_) process_->terminate();
}

RosEnv Master::env() const {
  RosEnv e;
  e.master_uri = uri_;
  e.ip = host_;
  e.home = home_;
  return e;
}

int shell(const std::string& command, std::string* output) {
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::array<char, 4096> buf{};
  std::string out;
  while (std::fgets(buf.data(), int(buf.size()), p)) out += buf.data();
  const int st = ::pclose(p);
  if (output) *output = out;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

bool Lan::available(std::string* why) {
  if (::geteuid() != 0) {
    if (why) *why = "not root";
    return false;
  }
  std::string out;
  if (shell("ip netns add rgbdp_probe && ip netns exec rgbdp_probe ip link add b0 type bridge && ip netns del rgbdp_probe", &out) != 0) {
    shell("ip netns del rgbdp_probe");
    if (why) *why = "ip netns / bridges not usable here: " + out;
    return false;
  }
  return true;
}

std::string Lan::hubAddress() const { return "10." + std::to_string(net_) + ".0.1"; }
std::string Lan::hostAddress(int i) const { return "10." + std::to_string(net_) + ".0." + std::to_string(2 + i); }

Lan::Lan(const std::string& prefix, int hosts, int net) : prefix_(prefix), hosts_(hosts), net_(net) {
  removeNamespaces();  // left over from a crashed run
  const std::string hub = hubNamespace();
  std::string cmd = "set -e; ip netns add " + hub + "; ip -n " + hub + " link set lo up; ip -n " + hub +
                    " link add br0 type bridge; ip -n " + hub + " addr add " + hubAddress() + "/24 dev br0; ip -n " + hub +
                    " link set br0 up;";
  for (int i = 0; i < hosts; ++i) {
    const std::string ns = hostNamespace(i);
    const std::string a = prefix_ + "a" + std::to_string(i), b = prefix_ + "b" + std::to_string(i);
    cmd += " ip netns add " + ns + "; ip -n " + ns + " link set lo up; ip link add " + a + " type veth peer name " + b +
           "; ip link set " + a + " netns " + hub + "; ip link set " + b + " netns " + ns + "; ip -n " + hub + " link set " + a +
           " master br0; ip -n " + hub + " link set " + a + " up; ip -n " + ns + " addr add " + hostAddress(i) + "/24 dev " + b +
           "; ip -n " + ns + " link set " + b + " up;";
  }
  std::string out;
  if (shell(cmd, &out) != 0) {
    removeNamespaces();
    throw std::runtime_error("network namespaces: " + out);
  }
}

void Lan::removeNamespaces() {
  shell("ip netns del " + hubNamespace());
  for (int i = 0; i < hosts_; ++i) shell("ip netns del " + hostNamespace(i));
}

Lan::~Lan() { removeNamespaces(); }

}  // namespace rgbd_people::ros_harness
