// configFromParameters: ROS private parameters -> Config through the parameter table.
#include "rgbd_people/config/config.h"
#include "rgbd_people_ros/params.h"

#include <xmlrpcpp/XmlRpcValue.h>

#include <algorithm>
#include <iomanip>
#include <set>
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
  // A private parameter "<section>/<key>" under a section of the parameter table sets section.key;
  // one under a known section with an unknown key is a misspelling. One call to the master for the
  // names, one per parameter set (not one per table row).
  std::set<std::string> sections, keys;
  for (const ParameterInfo& p : listParameters()) {
    keys.insert(p.key);
    sections.insert(p.key.substr(0, p.key.find('.')));
  }
  const std::string prefix = private_nh.getNamespace() + "/";
  std::vector<std::string> names;
  private_nh.getParamNames(names);
  std::sort(names.begin(), names.end());
  for (const std::string& full : names) {
    if (full.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = full.substr(prefix.size());
    const auto slash = rest.find('/');
    if (slash == std::string::npos || !sections.count(rest.substr(0, slash))) continue;
    const std::string key = rest.substr(0, slash) + "." + rest.substr(slash + 1);
    if (!keys.count(key)) throw Error("ROS parameter " + full, "unknown parameter " + key + " (docs/parameters.md)");
    XmlRpc::XmlRpcValue v;
    if (!private_nh.getParam(rest, v)) continue;
    const std::string text = valueText(v, full);
    setParameter(config, key, text);
    if (applied) *applied += key + "=" + text + "\n";
  }
  config.ros.validate();
  return config;
}

std::string stringParameter(const ros::NodeHandle& private_nh, const std::string& name, const std::string& fallback) {
  std::string v;
  return private_nh.getParam(name, v) ? v : fallback;
}

}  // namespace rgbd_people::ros_adapter
