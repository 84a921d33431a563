#include "rgbd_people/config/config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>
#include <type_traits>

#include "rgbd_people/core/error.h"

namespace rgbd_people {

namespace {

// A visitor that walks every parameter, giving its dotted key and a setter/getter pair.
struct Entry {
  ParameterInfo info;
  std::function<bool(const std::string&, std::string*)> set;
};

class Collector {
 public:
  explicit Collector(std::vector<Entry>& out) : out_(out) {}
  template <class Section>
  void section(const char* name, Section& s) {
    prefix_ = name;
    s.visit(*this);
  }
  template <class T>
  void operator()(const char* key, T& value, const char* unit, const char* description, const char* source) {
    Entry e;
    e.info = {prefix_ + "." + key, optionTypeName<T>(), formatOption(value), unit, description, source};
    T* ptr = &value;
    e.set = [ptr](const std::string& text, std::string* problem) { return parseOption(text, *ptr, problem); };
    out_.push_back(std::move(e));
  }

 private:
  std::vector<Entry>& out_;
  std::string prefix_;
};

std::vector<Entry> entries(Config& config) {
  std::vector<Entry> out;
  Collector c(out);
  config.visit(c);
  return out;
}

// "'x' is not a valid double (finite number)" for the scalar types; enumerations and number lists
// say what they take ("'x': must be one of auto, locked", "'1,2': expected 4 numbers, got 2").
std::string invalidValue(const std::string& text, const ParameterInfo& info, const std::string& problem) {
  const std::string shown = "'" + printableExcerpt(text) + "'";
  if (info.type == "bool" || info.type == "int" || info.type == "double" || info.type == "string")
    return shown + " is not a valid " + info.type + (info.type == "double" ? " (finite number)" : "");
  return shown + ": " + problem;
}

std::string sourceOf(const std::string& source, const std::string& key) { return source + " (" + key + ")"; }

}  // namespace

std::vector<ParameterInfo> listParameters(const Config& config) {
  Config copy = config;
  std::vector<ParameterInfo> out;
  for (const Entry& e : entries(copy)) out.push_back(e.info);
  return out;
}

void loadConfigText(const std::string& yaml, const std::string& source, Config& config) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw Error(source, std::string("not valid YAML: ") + e.what());
  }
  if (root.IsNull()) return;  // an empty file changes nothing
  if (!root.IsMap()) throw Error(source, "a config file must be a map of sections (io:, output:, ...)");
  Config work = config;  // all or nothing: a bad key leaves `config` untouched
  std::vector<Entry> all = entries(work);
  std::map<std::string, Entry*> byKey;
  for (Entry& e : all) byKey[e.info.key] = &e;
  try {
  for (const auto& sec : root) {
    const std::string section = sec.first.as<std::string>();
    if (!sec.second.IsMap()) throw Error(sourceOf(source, section), "section must be a map of key: value");
    for (const auto& kv : sec.second) {
      const std::string key = section + "." + kv.first.as<std::string>();
      auto it = byKey.find(key);
      if (it == byKey.end())
        throw Error(sourceOf(source, key), "unknown parameter (rgbd-people config dump lists them all)");
      // An empty value ("key:") is the empty text: no plane, no file, ... (and an error for a number).
      if (!kv.second.IsScalar() && !kv.second.IsNull())
        throw Error(sourceOf(source, key), "value must be a single " + it->second->info.type);
      const std::string text = kv.second.IsNull() ? std::string() : kv.second.Scalar();
      std::string problem;
      if (!it->second->set(text, &problem)) throw Error(sourceOf(source, key), invalidValue(text, it->second->info, problem));
    }
  }
  } catch (const YAML::Exception& e) {
    throw Error(source, std::string("malformed config: ") + e.what());
  }
  config = work;
}

void loadConfigFile(const std::string& path, Config& config) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open config file");
  std::stringstream s;
  s << in.rdbuf();
  loadConfigText(s.str(), path, config);
}

void setParameter(Config& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) throw Error("--set " + assignment, "expected section.key=value");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  Config work = config;
  for (Entry& e : entries(work)) {
    if (e.info.key != key) continue;
    std::string problem;
    if (!e.set(value, &problem)) throw Error("--set " + assignment, invalidValue(value, e.info, problem));
    config = work;
    return;
  }
  throw Error("--set " + assignment, "unknown parameter '" + key + "' (rgbd-people config dump lists them all)");
}

void setParameter(Config& config, const std::string& key, const std::string& text) {
  const std::string section = key.substr(0, key.find('.'));
  const std::string name = key.find('.') == std::string::npos ? key : key.substr(key.find('.') + 1);
  Config work = config;
  for (Entry& e : entries(work)) {
    if (e.info.key != key) continue;
    std::string problem;
    if (!e.set(text, &problem)) {
      const bool scalar = e.info.type == "bool" || e.info.type == "int" || e.info.type == "double" || e.info.type == "string";
      throw Error(section, name + ": " + (scalar ? invalidValue(text, e.info, problem)
                                                 : problem + " (got '" + printableExcerpt(text) + "')"));
    }
    config = work;
    return;
  }
  throw Error(key, "unknown parameter (rgbd-people config dump lists them all)");
}

std::string dumpConfigYaml(const Config& config) {
  std::ostringstream s;
  s << "# rgbd_people configuration: every parameter with its value.\n"
       "# Load with --config FILE; keys left out keep their defaults. See docs/parameters.md.\n";
  std::string section;
  for (const ParameterInfo& p : listParameters(config)) {
    const std::string sec = p.key.substr(0, p.key.find('.'));
    if (sec != section) {
      s << sec << ":\n";
      section = sec;
    }
    const std::string key = p.key.substr(p.key.find('.') + 1);
    std::string value = p.default_value;
    if (p.type == "string" || p.type.find("numbers") != std::string::npos) value = "\"" + value + "\"";
    s << "  " << key << ": " << value << "  # " << p.description << " [" << p.unit << "]; " << p.source << "\n";
  }
  return s.str();
}

std::string parametersMarkdown() {
  // A '|' inside a cell would split it: Markdown tables take it escaped.
  auto cell = [](const std::string& text) {
    std::string out;
    for (char c : text) {
      if (c == '|') out += '\\';
      out += c;
    }
    return out;
  };
  std::ostringstream s;
  s << "| key | type | default | unit | meaning | source |\n|---|---|---|---|---|---|\n";
  for (const ParameterInfo& p : listParameters())
    s << "| `" << p.key << "` | " << p.type << " | " << cell(p.default_value) << " | " << cell(p.unit) << " | "
      << cell(p.description) << " | " << cell(p.source) << " |\n";
  return s.str();
}

std::vector<std::string> configProblems(const Config& config) {
  std::vector<std::string> out;
  // Each section's own validate() (the one its component runs) throws Error("<section>", "<key>: ...");
  // the sections are checked one by one so that every section's first problem is reported.
  auto check = [&](const char* section, auto&& validate_section) {
    try {
      validate_section();
    } catch (const Error& e) {
      out.push_back(std::string(section) + "." + e.problem());  // problem: "<key>: <what is allowed>"
    }
  };
  check("io", [&] { config.io.validate(); });
  check("output", [&] { config.output.validate(); });
  check("sensor", [&] { config.sensor.validate(); });
  check("sim_skeleton", [&] { config.sim_skeleton.validate(); });
  check("ground", [&] { config.ground.validate(); });
  check("detector", [&] { config.detector.validate(); });
  check("color_classifier", [&] { config.color_classifier.validate(); });
  check("tracker", [&] { config.tracker.validate(); });
  check("reid", [&] { config.reid.validate(); });
  check("reid_track", [&] { config.reid_track.validate(); });
  check("reid_longterm", [&] { config.reid_longterm.validate(); });
  check("reid_frames", [&] { config.reid_frames.validate(); });
  check("reid_face", [&] { config.reid_face.validate(); });
  check("skeleton", [&] { config.skeleton.validate(); });
  check("skeleton_train", [&] { config.skeleton_train.validate(); });
  check("action", [&] { config.action.validate(); });
  check("ros", [&] { config.ros.validate(); });
  return out;
}

void validate(const Config& config) {
  const std::vector<std::string> problems = configProblems(config);
  if (!problems.empty()) throw Error("config", problems.front());
}

}  // namespace rgbd_people
