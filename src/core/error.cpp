#include "rgbd_people/core/error.h"

namespace rgbd_people {

namespace {
std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}
std::string compose(const std::string& source, const std::string& problem) {
  return oneLine(source.empty() ? problem : source + ": " + problem);
}
}  // namespace

Error::Error(std::string source, std::string problem)
    : std::runtime_error(compose(source, problem)), source_(std::move(source)), problem_(std::move(problem)) {}

}  // namespace rgbd_people
