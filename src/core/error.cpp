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

std::string printableExcerpt(std::string_view text, std::size_t max_len) {
  std::string out(text.substr(0, max_len));
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) c = '?';
  }
  if (text.size() > max_len) out += "...";
  return out;
}

Error::Error(std::string source, std::string problem)
    : std::runtime_error(compose(source, problem)), source_(std::move(source)), problem_(std::move(problem)) {}

}  // namespace rgbd_people
