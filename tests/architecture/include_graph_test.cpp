// The room graph of docs/architecture.md, enforced: every #include of src/, include/, apps/ and ros/
// must point into the including room itself or into a room the graph lets it use.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace fs = std::filesystem;
namespace test = rgbd_people::test;

namespace {

using Graph = std::map<std::string, std::set<std::string>>;  // room -> rooms it may include

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t`");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t`");
  return s.substr(a, b - a + 1);
}

// The table between <!-- BEGIN ROOM GRAPH --> and <!-- END ROOM GRAPH --> of docs/architecture.md:
// "| room | may include |" rows, the second cell a comma-separated list or "-".
Graph readGraph(std::string* problem) {
  const std::string doc = readText(test::sourcePath("docs/architecture.md"));
  const std::string begin = "<!-- BEGIN ROOM GRAPH -->", end = "<!-- END ROOM GRAPH -->";
  const auto b = doc.find(begin), e = doc.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) {
    *problem = "docs/architecture.md has no room graph between " + begin + " and " + end;
    return {};
  }
  Graph g;
  std::istringstream rows(doc.substr(b + begin.size(), e - b - begin.size()));
  std::string line;
  while (std::getline(rows, line)) {
    if (line.rfind("|", 0) != 0 || line.find("---") != std::string::npos) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream c(line.substr(1));
    while (std::getline(c, cell, '|')) cells.push_back(trim(cell));
    if (cells.size() < 2 || cells[0] == "room") continue;
    std::set<std::string>& deps = g[cells[0]];
    std::istringstream d(cells[1]);
    std::string dep;
    while (std::getline(d, dep, ',')) {
      dep = trim(dep);
      if (!dep.empty() && dep != "-") deps.insert(dep);
    }
  }
  return g;
}

// The room of a file of the tree: include/rgbd_people/<room>/..., src/<room>/... (src/reid3d: reid),
// apps/... (apps), ros/... (ros); empty for another place.
std::string roomOf(const fs::path& relative) {
  auto it = relative.begin();
  if (it == relative.end()) return {};
  const std::string top = it->string();
  if (top == "apps" || top == "ros") return top;
  if (top == "include") {
    if (++it == relative.end() || it->string() != "rgbd_people") return {};
    if (++it == relative.end()) return {};
    const fs::path rest = *it;
    return ++it == relative.end() ? std::string() : rest.string();  // rgbd_people/<room>/<file>
  }
  if (top == "src") {
    if (++it == relative.end()) return {};
    const std::string room = it->string();
    return room == "reid3d" ? "reid" : room;
  }
  return {};
}

struct Finding {
  std::string where;  // "<file>:<line>"
  std::string what;
};

}  // namespace

// Every quoted #include of the library, the CLI and the ROS adapters goes to the including room or to
// a room the graph allows; library headers use no private header and no PCL; only ros/ uses ROS.
TEST(IncludeGraph, EveryIncludeFollowsTheRoomGraphOfTheArchitectureDocument) {
  std::string problem;
  const Graph graph = readGraph(&problem);
  ASSERT_TRUE(problem.empty()) << problem;
  ASSERT_GE(graph.size(), 10u) << "the room graph of docs/architecture.md lists " << graph.size() << " rooms";
  for (const auto& [room, deps] : graph)
    for (const std::string& d : deps) EXPECT_TRUE(graph.count(d)) << room << " may include '" << d << "', which is no room";

  const fs::path root = test::sourcePath("");
  const std::regex include_line(R"(^\s*#\s*include\s*([<"])([^">]+)[">])");
  std::vector<Finding> findings;
  std::size_t files = 0, includes = 0;
  for (const char* top : {"include", "src", "apps", "ros"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const fs::path& path = entry.path();
      const std::string ext = path.extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp" && ext != ".hpp")) continue;
      const fs::path rel = fs::relative(path, root);
      const std::string room = roomOf(rel);
      if (room.empty()) continue;
      ++files;
      if (!graph.count(room)) {
        findings.push_back({rel.string(), "room '" + room + "' is not in the room graph of docs/architecture.md"});
        continue;
      }
      const bool public_header = *rel.begin() == "include";
      std::istringstream text(readText(path));
      std::string line;
      int number = 0;
      while (std::getline(text, line)) {
        ++number;
        std::smatch m;
        if (!std::regex_search(line, m, include_line)) continue;
        ++includes;
        const std::string target = m[2].str();
        const std::string where = rel.string() + ":" + std::to_string(number);
        if (m[1].str() == "<") {
          // Middleware and heavy libraries stay at the edge (docs/architecture.md, "Rules").
          const bool ros = target.rfind("ros/", 0) == 0 || target.rfind("tf2", 0) == 0 || target.rfind("rosbag/", 0) == 0 ||
                           target.rfind("nodelet/", 0) == 0 || target.rfind("sensor_msgs/", 0) == 0;
          if (ros && room != "ros") findings.push_back({where, "includes ROS (" + target + ") outside ros/"});
          if (target.rfind("pcl/", 0) == 0 && (public_header || (room != "baseline" && rel.string().find("reid3d") == std::string::npos)))
            findings.push_back({where, "includes PCL (" + target + ") outside src/baseline and src/reid3d"});
          continue;
        }
        std::string to;
        if (target.rfind("rgbd_people/", 0) == 0) {
          to = roomOf(fs::path("include") / target);
        } else if (target.rfind("rgbd_people_ros/", 0) == 0 || target.rfind("rgbd_people_msgs/", 0) == 0) {
          to = "ros";
        } else {
          // A private header beside the file (or ../room/x.h): its room is where it lies.
          const fs::path resolved = (path.parent_path() / target).lexically_normal();
          if (!fs::exists(resolved)) continue;  // a generated header (version, messages)
          to = roomOf(fs::relative(resolved, root));
          if (public_header && *fs::relative(resolved, root).begin() != "include")
            findings.push_back({where, "a public header includes the private header " + target});
        }
        if (to.empty() || to == room) continue;
        if (!graph.at(room).count(to))
          findings.push_back({where, room + " may not include " + to + " (" + target + "); the room graph of docs/architecture.md allows " +
                                         (graph.at(room).empty() ? std::string("none") : [&] {
                                           std::string s;
                                           for (const std::string& d : graph.at(room)) s += (s.empty() ? "" : ", ") + d;
                                           return s;
                                         }())});
      }
    }
  }
  EXPECT_GT(files, 200u);
  EXPECT_GT(includes, 1000u);
  for (const Finding& f : findings) ADD_FAILURE() << f.where << ": " << f.what;
}

// The check itself finds a forbidden include: an algorithm room including io/ is reported.
TEST(IncludeGraph, TheGraphForbidsAlgorithmsFromIncludingIo) {
  std::string problem;
  const Graph graph = readGraph(&problem);
  ASSERT_TRUE(problem.empty()) << problem;
  for (const char* room : {"detect", "track", "reid", "pose", "action", "eval", "viz"}) {
    ASSERT_TRUE(graph.count(room)) << room;
    EXPECT_FALSE(graph.at(room).count("io")) << room << " may include io";
    EXPECT_FALSE(graph.at(room).count("config")) << room << " may include config";
  }
  EXPECT_TRUE(graph.at("core").empty());
  EXPECT_EQ(roomOf("src/reid3d/descriptors3d.cpp"), "reid");
  EXPECT_EQ(roomOf("include/rgbd_people/detect/options.h"), "detect");
  EXPECT_EQ(roomOf("apps/cli.h"), "apps");
  EXPECT_EQ(roomOf("tests/core/x.cpp"), "");
}
