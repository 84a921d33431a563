// configFromParameters: ROS private parameters -> Config through the parameter table.
#include "rgbd_people_ros/params.h"

#include <xmlrpcpp/XmlRpcValue.h>

#include <iomanip>
#include <sstream>
#include <vector>

#include "rgbd_people/core/error.h"

namespace rgbd_people::ros_adapter {

namespace {

std::string valueText(XmlRpc::XmlRpcValue& v, const std::string& name) {
  std::ostringstream s;
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return bool(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt: return std::to_string(int(v));
    case XmlRpc::XmlRpcValue::TypeDouble: s << std::setprecision(17) << double(v); return s.str();
    case XmlRpc::XmlRpcValue::TypeString: return std::string(v);
    default: throw Error("ROS parameter " + name, "must be a bool, number or string");
  }
}

}  // namespace

Config configFromParameters(const ros::NodeHandle& private_nh, std::string* applied) {
  Config config;
  std::string file;
  if (private_nh.getParam("config_file", file) && !file.empty()) {
    loadConfigFile(file, config);
    if (applied) *applied += "config_file=" + file + "\n";
  }
  // Sections of the parameter table: a private parameter "<section>/<key>" sets section.key.
  std::vector<std::string> sections;
  for (const ParameterInfo& p : listParameters()) {
    const std::string section = p.key.substr(0, p.key.find('.'));
    if (sections.empty() || sections.back() != section) sections.push_back(section);
  }
  const std::string prefix = private_nh.getNamespace() + "/";
  for (const ParameterInfo& p : listParameters()) {
    std::string name = p.key;
    name[name.find('.')] = '/';
    XmlRpc::XmlRpcValue v;
    if (!private_nh.getParam(name, v)) continue;
    const std::string text = valueText(v, prefix + name);
    setParameter(config, p.key + "=" + text);
    if (applied) *applied += p.key + "=" + text + "\n";
  }
  // Catch misspelt keys: a private parameter under a section name that is not in the table.
  std::vector<std::string> names;
  private_nh.getParamNames(names);
  for (const std::string& full : names) {
    if (full.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = full.substr(prefix.size());
    const auto slash = rest.find('/');
    if (slash == std::string::npos) continue;
    const std::string section = rest.substr(0, slash);
    bool known_section = false;
    for (const std::string& s : sections) known_section |= s == section;
    if (!known_section) continue;
    const std::string key = section + "." + rest.substr(slash + 1);
    bool known = false;
    for (const ParameterInfo& p : listParameters()) known |= p.key == key;
    if (!known) throw Error("ROS parameter " + full, "unknown parameter " + key + " (docs/parameters.md)");
  }
  config.ros.validate();
  return config;
}

std::string stringParameter(const ros::NodeHandle& private_nh, const std::string& name, const std::string& fallback) {
  std::string v;
  return private_nh.getParam(name, v) ? v : fallback;
}

}  // namespace rgbd_people::ros_adapter
