// bench_ros: frame rates of the ROS detector and tracker (docs/ros.md, "Speed"; thesis Table 3.11),
// one stream and three, nodes and nodelets, one host and emulated hosts (network namespaces), next
// to the library alone on the same frames in the same run. Not a test: run it and read the table.
//
//   bench_ros [--frames N] [--repeats R] [--scale S] [--window W] [--no-netns]
//
// Frames are generated once (the tracking suite's three static cameras, ktp-random-walk-still) and
// converted to messages before timing. The feeder keeps at most W frames in flight per camera (it
// publishes frame i when the detections of frame i - W are back), so nothing is dropped and the
// rate is the pipeline's throughput on this machine. A rate is frames per stream per second from the
// first publish to the last detection array (detector) or track array (detector + tracker).
#include <nodelet/loader.h>
#include <ros/ros.h>
#include <rgbd_people_msgs/DetectionArray.h>
#include <rgbd_people_msgs/TrackArray.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "rgbd_people/core/statistics.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/sim/world.h"
#include "rgbd_people/suites/tracking_suite.h"
#include "rgbd_people/track/tracker.h"
#include "rgbd_people_ros/frame_conversions.h"
#include "rgbd_people_ros/msg_conversions.h"
#include "rgbd_people_ros/nodelets.h"
#include "ros_harness.h"

using namespace rgbd_people;
namespace h = rgbd_people::ros_harness;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }


/// One camera's frames as the messages a driver would publish.
struct Stream {
  std::string name;
  std::vector<Frame> frames;
  std::vector<sensor_msgs::Image> depth, color;
  std::vector<sensor_msgs::CameraInfo> depth_info, color_info;
  std::vector<tf2_msgs::TFMessage> tf;
};

std::vector<Stream> makeStreams(std::size_t frames, double scale, const Config& cfg) {
  std::vector<Stream> out;
  for (int c = 0; c < 3; ++c) {
    Config sc = cfg;
    sc.sensor.resolution_scale = scale;
    sim::World world(suites::staticCameraScenario("ktp-random-walk-still", c, 3), sc, 3 + 1000 * std::uint64_t(c + 1), frames);
    Stream s;
    s.name = "cam" + std::to_string(c + 1);
    sim::WorldFrame wf;
    while (world.next(wf)) {
      Frame f = wf.sensor.frame;
      f.stamp += 100.0 + 0.011 * c;
      f.frame_id = s.name + "_optical";
      const std_msgs::Header hd = ros_adapter::headerOf(f);
      s.depth.push_back(ros_adapter::depthToImage(f.depth, hd));
      s.color.push_back(ros_adapter::colorToImage(f.color, hd));
      s.depth_info.push_back(ros_adapter::cameraInfoFromIntrinsics(f.depth_intrinsics, hd));
      s.color_info.push_back(ros_adapter::cameraInfoFromIntrinsics(f.color_intrinsics, hd));
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(ros_adapter::stampedTransform(hd.stamp, cfg.ros.world_frame, f.frame_id, *f.sensor_pose));
      s.tf.push_back(tf);
      s.frames.push_back(std::move(f));
    }
    out.push_back(std::move(s));
  }
  return out;
}

/// The library alone: detection per stream, and detection + fused tracking, frames per second per stream.
std::pair<double, double> libraryRates(const std::vector<Stream>& streams, std::size_t n, const Config& cfg) {
  std::vector<std::unique_ptr<detect::PeopleDetector>> detectors;
  for (std::size_t c = 0; c < n; ++c) detectors.push_back(std::make_unique<detect::PeopleDetector>(cfg.detector, cfg.ground));
  track::Tracker tracker(cfg.tracker, cfg.color_classifier);
  track::FrameFuser fuser(cfg.tracker.max_delay);
  double detect_s = 0;
  const auto t0 = Clock::now();
  const std::size_t frames = streams[0].frames.size();
  for (std::size_t i = 0; i < frames; ++i)
    for (std::size_t c = 0; c < n; ++c) {
      Frame f = streams[c].frames[i];
      f.index = std::int64_t(i);
      const auto t1 = Clock::now();
      const detect::DetectionResult r = detectors[c]->detect(f);
      detect_s += since(t1);
      const auto msg = ros_adapter::toMessage(r, f, cfg, streams[c].name);
      for (auto& in : fuser.push(ros_adapter::toTrackerInput(msg, *f.sensor_pose))) tracker.update(in);
    }
  for (auto& in : fuser.flush()) tracker.update(in);
  const double total_s = since(t0);
  return {double(frames) / detect_s, double(frames) / total_s};
}

/// Publishes streams, counts what comes back.
class Rig {
 public:
  Rig(ros::NodeHandle& nh, const std::vector<Stream>& streams, std::size_t n) : streams_(streams), n_(n), detections_(n, 0) {
    for (std::size_t c = 0; c < n; ++c) {
      const std::string ns = "/" + streams[c].name;
      pubs_.push_back({nh.advertise<sensor_msgs::Image>(ns + "/depth/image", 10), nh.advertise<sensor_msgs::CameraInfo>(ns + "/depth/camera_info", 10),
                       nh.advertise<sensor_msgs::Image>(ns + "/rgb/image", 10), nh.advertise<sensor_msgs::CameraInfo>(ns + "/rgb/camera_info", 10)});
    }
    tf_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
    det_sub_ = nh.subscribe<rgbd_people_msgs::DetectionArray>("/detections", 1000, [this](const rgbd_people_msgs::DetectionArray::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t c = 0; c < n_; ++c)
        if (streams_[c].name == m->sensor_id) ++detections_[c];
      last_detection_ = Clock::now();
    });
    track_sub_ = nh.subscribe<rgbd_people_msgs::TrackArray>("/tracks", 1000, [this](const rgbd_people_msgs::TrackArray::ConstPtr&) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++tracks_;
      track_times_.push_back(Clock::now());
    });
  }
  /// `detection_publishers`: the detector processes to wait for (publishers in this process, the
  /// nodelets, count as one).
  bool connected(double timeout, std::size_t detection_publishers) {
    const auto t0 = Clock::now();
    while (since(t0) < timeout) {
      bool all = det_sub_.getNumPublishers() >= detection_publishers && track_sub_.getNumPublishers() >= 1;
      for (auto& p : pubs_)
        for (auto& q : p) all = all && q.getNumSubscribers() > 0;
      if (all) {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::cerr << "bench_ros: detection publishers " << det_sub_.getNumPublishers() << " of " << detection_publishers << ", track publishers "
              << track_sub_.getNumPublishers() << ", image subscribers";
    for (auto& p : pubs_)
      for (auto& q : p) std::cerr << " " << q.getNumSubscribers();
    std::cerr << "\n";
    return false;
  }
  /// Feeds every frame with `window` frames in flight per stream; returns (detector fps, tracker fps)
  /// per stream, or zeros when something stalled.
  std::pair<double, double> run(std::size_t window) {
    const std::size_t frames = streams_[0].frames.size();
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < frames; ++i) {
      for (std::size_t c = 0; c < n_; ++c) {
        tf_.publish(streams_[c].tf[i]);
        pubs_[c][1].publish(streams_[c].depth_info[i]);
        pubs_[c][3].publish(streams_[c].color_info[i]);
        pubs_[c][2].publish(streams_[c].color[i]);
        pubs_[c][0].publish(streams_[c].depth[i]);
      }
      if (i + 1 < window) continue;
      const std::size_t want = i + 1 - (window - 1);
      if (!waitFor([&] {
            for (std::size_t c = 0; c < n_; ++c)
              if (detections_[c] < want) return false;
            return true;
          }, 30.0))
        return {0, 0};
    }
    const std::size_t total = frames * n_;
    if (!waitFor([&] { return tracks_ >= total; }, 30.0)) {
      std::cerr << "bench_ros: " << tracks_ << " track arrays of " << total << "\n";
      return {0, 0};
    }
    // The tracker rate ends with the last array it could fuse while frames kept coming: the arrays
    // within tracker.max_delay of the newest stamp wait for the idle flush (ros.idle_flush), which
    // is the end of the stream, not throughput.
    double newest = 0;
    for (std::size_t c = 0; c < n_; ++c) newest = std::max(newest, streams_[c].frames.back().stamp);
    std::size_t held = 0;
    for (std::size_t c = 0; c < n_; ++c)
      for (const Frame& f : streams_[c].frames) held += f.stamp > newest - max_delay_;
    std::lock_guard<std::mutex> lock(mutex_);
    const double det_s = std::chrono::duration<double>(last_detection_ - t0).count();
    const double trk_s = std::chrono::duration<double>(track_times_[total - held - 1] - t0).count();
    return {double(frames) / det_s, double(total - held) / double(n_) / trk_s};
  }

 private:
  bool waitFor(const std::function<bool()>& pred, double timeout) {
    const auto t0 = Clock::now();
    while (true) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (pred()) return true;
      }
      if (since(t0) > timeout) return false;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  const std::vector<Stream>& streams_;
  std::size_t n_;
  std::vector<std::vector<ros::Publisher>> pubs_;
  ros::Publisher tf_;
  ros::Subscriber det_sub_, track_sub_;
  std::mutex mutex_;
  std::vector<std::size_t> detections_;
  std::size_t tracks_ = 0;
  Clock::time_point last_detection_;
  std::vector<Clock::time_point> track_times_;
  double max_delay_ = Config().tracker.max_delay;
};

std::string nodeBin(const std::string& name) { return std::string(RGBDP_ROS_BIN_DIR) + "/" + name; }

struct Row {
  std::string setup;
  std::size_t streams;
  std::vector<double> det, trk;
};

}  // namespace

int main(int argc, char** argv) {
  std::size_t frames = 90, window = 2;
  int repeats = 3;
  double scale = 0.5;
  bool use_netns = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--frames") frames = std::stoul(value());
      else if (a == "--repeats") repeats = std::stoi(value());
      else if (a == "--scale") scale = std::stod(value());
      else if (a == "--window") window = std::stoul(value());
      else if (a == "--no-netns") use_netns = false;
      else throw std::runtime_error("unknown option " + a);
    } catch (const std::exception& e) {
      std::cerr << "bench_ros: " << e.what() << "\nusage: bench_ros [--frames N] [--repeats R] [--scale S] [--window W] [--no-netns]\n";
      return 2;
    }
  }
  if (frames < window || repeats < 1 || window < 1) {
    std::cerr << "bench_ros: need frames >= window >= 1 and repeats >= 1\n";
    return 2;
  }
  const Config cfg;
  std::cerr << "bench_ros: generating 3 x " << frames << " frames at scale " << scale << "\n";
  const std::vector<Stream> streams = makeStreams(frames, scale, cfg);
  const std::string dir = std::filesystem::temp_directory_path().string() + "/rgbdp-bench-ros-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string config = dir + "/config.yaml";
  {
    FILE* f = std::fopen(config.c_str(), "w");
    const std::string y = dumpConfigYaml(cfg);
    std::fwrite(y.data(), 1, y.size(), f);
    std::fclose(f);
  }
  std::string why;
  const bool netns = use_netns && h::Lan::available(&why);
  std::unique_ptr<h::Lan> lan;
  if (netns) {
    lan = std::make_unique<h::Lan>("rgbdpb" + std::to_string(getpid() % 10000), 3, 202);
    h::enterNamespace(lan->hubNamespace());
  } else if (use_netns) {
    std::cerr << "bench_ros: no network namespaces (" << why << "): the distributed rows are skipped\n";
  }
  const std::string host = netns ? lan->hubAddress() : "127.0.0.1";
  h::Master master(dir, host);
  const h::RosEnv env = master.env();
  ros::M_string remap{{"__master", env.master_uri}, {"__ip", env.ip}};
  setenv("ROS_HOME", dir.c_str(), 1);
  ros::init(remap, "rgbdp_bench_ros", ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();

  std::vector<Row> rows;
  Row lib1{"library alone, one process", 1, {}, {}}, lib3{"library alone, one process", 3, {}, {}};
  for (int r = 0; r < repeats; ++r) {
    auto a = libraryRates(streams, 1, cfg);
    lib1.det.push_back(a.first), lib1.trk.push_back(a.second);
    auto b = libraryRates(streams, 3, cfg);
    lib3.det.push_back(b.first), lib3.trk.push_back(b.second);
  }
  // Nodes: one process per detector and one tracker, on this host or one host per detector.
  auto runNodes = [&](const std::string& setup, std::size_t n, bool distributed) {
    Row row{setup, n, {}, {}};
    for (int r = 0; r < repeats; ++r) {
      std::vector<std::unique_ptr<h::Process>> procs;
      for (std::size_t c = 0; c < n; ++c) {
        h::RosEnv e = env;
        if (distributed) e.ip = lan->hostAddress(int(c));
        procs.push_back(std::make_unique<h::Process>(
            std::vector<std::string>{nodeBin("rgbd_people_detector"), "__name:=detector", "__ns:=" + streams[c].name, "_config_file:=" + config,
                                     "_sensor_id:=" + streams[c].name, "detections:=/detections"},
            e, dir + "/detector.log", distributed ? lan->hostNamespace(int(c)) : ""));
      }
      procs.push_back(std::make_unique<h::Process>(std::vector<std::string>{nodeBin("rgbd_people_tracker"), "__name:=tracker", "_config_file:=" + config}, env,
                                                   dir + "/tracker.log"));
      Rig rig(nh, streams, n);
      if (!rig.connected(30.0, n)) {
        std::cerr << "bench_ros: " << setup << ": nodes did not connect (see " << dir << ")\n";
        return row;
      }
      const auto [d, t] = rig.run(window);
      row.det.push_back(d), row.trk.push_back(t);
    }
    return row;
  };
  // Nodelets: both in this process (a nodelet manager), the images published from this process too.
  auto runNodelets = [&](std::size_t n) {
    Row row{"nodelets, one process", n, {}, {}};
    for (int r = 0; r < repeats; ++r) {
      const boost::function<boost::shared_ptr<nodelet::Nodelet>(const std::string&)> make =
          [](const std::string& type) -> boost::shared_ptr<nodelet::Nodelet> {
        if (type == "rgbd_people/Detector") return boost::make_shared<ros_adapter::DetectorNodelet>();
        if (type == "rgbd_people/Tracker") return boost::make_shared<ros_adapter::TrackerNodelet>();
        return nullptr;
      };
      nodelet::Loader loader(make);
      for (std::size_t c = 0; c < n; ++c) {
        const std::string name = "/" + streams[c].name + "/detector";
        ros::param::set(name + "/config_file", config);
        ros::param::set(name + "/sensor_id", streams[c].name);
        if (!loader.load(name, "rgbd_people/Detector", {{"/" + streams[c].name + "/detections", "/detections"}}, {}))
          std::cerr << "bench_ros: nodelet " << name << " did not load\n";
      }
      ros::param::set("/tracker/config_file", config);
      if (!loader.load("/tracker", "rgbd_people/Tracker", {}, {})) std::cerr << "bench_ros: nodelet /tracker did not load\n";
      {
        Rig rig(nh, streams, n);
        if (!rig.connected(30.0, 1)) {
          std::cerr << "bench_ros: nodelets did not connect (" << loader.listLoadedNodelets().size() << " loaded)\n";
          return row;
        }
        const auto [d, t] = rig.run(window);
        row.det.push_back(d), row.trk.push_back(t);
      }
      loader.clear();
    }
    return row;
  };
  rows.push_back(lib1);
  rows.push_back(runNodes("nodes, one host", 1, false));
  rows.push_back(runNodelets(1));
  rows.push_back(lib3);
  rows.push_back(runNodes("nodes, one host", 3, false));
  rows.push_back(runNodelets(3));
  if (netns) rows.push_back(runNodes("nodes, 3 detector hosts + 1 tracker host (netns LAN, same 2 cores)", 3, true));

  const double lib_det_ms = 1000.0 / upperMedian(lib1.det), node_det_ms = 1000.0 / upperMedian(rows[1].det);
  std::printf("\n%zu frames per stream at %s, %d repeats (medians), %zu frames in flight per stream, %u cores\n\n", frames,
              scale == 0.5 ? "QVGA" : scale == 1.0 ? "VGA" : "scaled", repeats, window, std::thread::hardware_concurrency());
  std::printf("| set-up | streams | detector fps per stream | detector + tracker fps per stream | thesis Table 3.11 |\n|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    const char* thesis = "";
    if (r.setup.rfind("nodes, one host", 0) == 0 && r.streams == 1) thesis = "28 / 26 (PC1), 23 / 19 (PC2)";
    if (r.setup.rfind("nodes, one host", 0) == 0 && r.streams == 3) thesis = "- / 15 (PC2)";
    if (r.setup.rfind("nodes, 3 detector", 0) == 0) thesis = "58 / 31 (4 PCs)";
    std::printf("| %s | %zu | %.1f | %.1f | %s |\n", r.setup.c_str(), r.streams, upperMedian(r.det), upperMedian(r.trk), thesis);
  }
  std::printf("\ntransport overhead per frame (one stream, detector node against the library's detector): %.2f ms (%.2f vs %.2f ms)\n",
              node_det_ms - lib_det_ms, node_det_ms, lib_det_ms);
  spinner.stop();
  ros::shutdown();
  return 0;
}
