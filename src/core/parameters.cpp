#include "rgbd_people/core/parameters.h"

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

template <class T>
const char* typeName() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_same_v<T, int>) return "int";
  else if constexpr (std::is_same_v<T, double>) return "double";
  else return "string";
}

template <class T>
std::string toText(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_same_v<T, double>) {
    std::ostringstream s;
    s << std::setprecision(15) << value;
    return s.str();
  } else if constexpr (std::is_same_v<T, int>) {
    return std::to_string(value);
  } else {
    return value;
  }
}

// Parses `text` into `value` with the rules of the YAML scalar of its type.
template <class T>
bool fromText(const std::string& text, T& value) {
  std::istringstream s(text);
  if constexpr (std::is_same_v<T, bool>) {
    if (text == "true" || text == "True" || text == "1" || text == "yes") value = true;
    else if (text == "false" || text == "False" || text == "0" || text == "no") value = false;
    else return false;
    return true;
  } else if constexpr (std::is_same_v<T, std::string>) {
    value = text;
    return true;
  } else {
    T v{};
    s >> v;
    if (s.fail() || !(s >> std::ws).eof()) return false;
    if constexpr (std::is_same_v<T, double>)
      if (!std::isfinite(v)) return false;
    value = v;
    return true;
  }
}

// A visitor that walks every parameter, giving its dotted key and a setter/getter pair.
struct Entry {
  ParameterInfo info;
  std::function<bool(const std::string&)> set;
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
    e.info = {prefix_ + "." + key, typeName<T>(), toText(value), unit, description, source};
    T* ptr = &value;
    e.set = [ptr](const std::string& text) { return fromText(text, *ptr); };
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
      if (!kv.second.IsScalar()) throw Error(sourceOf(source, key), "value must be a single " + it->second->info.type);
      const std::string text = kv.second.Scalar();
      if (!it->second->set(text))
        throw Error(sourceOf(source, key), "'" + text + "' is not a valid " + it->second->info.type +
                                               (it->second->info.type == "double" ? " (finite number)" : ""));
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
    if (!e.set(value)) throw Error("--set " + assignment, "'" + value + "' is not a valid " + e.info.type);
    config = work;
    return;
  }
  throw Error("--set " + assignment, "unknown parameter '" + key + "' (rgbd-people config dump lists them all)");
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
    if (p.type == "string") value = "\"" + value + "\"";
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

}  // namespace rgbd_people
