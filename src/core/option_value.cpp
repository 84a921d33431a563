// The text form of option values (core/option_value.h).
#include "rgbd_people/core/option_value.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include "rgbd_people/core/error.h"

namespace rgbd_people {

std::string parseNumbers(std::string_view view, std::size_t count, double* out) {
  const std::string text(view);
  std::size_t got = 0;
  std::size_t i = 0;
  const std::size_t n = text.size();
  auto isSep = [](char c) { return c == ',' || c == ' ' || c == '\t'; };
  while (i < n) {
    while (i < n && (text[i] == ' ' || text[i] == '\t')) ++i;
    if (i >= n) break;
    if (text[i] == ',') return "empty value in \"" + printableExcerpt(text) + "\"";
    std::size_t j = i;
    while (j < n && !isSep(text[j])) ++j;
    const std::string token = text.substr(i, j - i);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      return "\"" + printableExcerpt(token) + "\" is not a finite number";
    if (got < count) out[got] = v;
    ++got;
    i = j;
    while (i < n && (text[i] == ' ' || text[i] == '\t')) ++i;
    if (i < n && text[i] == ',') {
      ++i;
      std::size_t k = i;
      while (k < n && (text[k] == ' ' || text[k] == '\t')) ++k;
      if (k >= n) return "trailing comma in \"" + printableExcerpt(text) + "\"";
    }
  }
  if (got != count) return "expected " + std::to_string(count) + " numbers, got " + std::to_string(got);
  return {};
}

std::string formatNumbers(const double* values, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) {
    if (i) out += ",";
    out += formatOption(values[i]);
  }
  return out;
}

void throwOptionError(const std::string& section, std::string_view key, std::string_view text,
                      const std::string& problem) {
  throw Error(section, std::string(key) + ": '" + printableExcerpt(std::string(text)) + "': " + problem);
}

std::string formatOption(bool value) { return value ? "true" : "false"; }
std::string formatOption(int value) { return std::to_string(value); }
std::string formatOption(double value) {
  std::ostringstream s;
  s << std::setprecision(15) << value;
  return s.str();
}
std::string formatOption(const std::string& value) { return value; }

namespace {

template <class T>
bool parseNumber(std::string_view view, T& value, std::string* problem) {
  std::istringstream s{std::string(view)};
  T v{};
  s >> v;
  if (s.fail() || !(s >> std::ws).eof()) {
    if (problem) *problem = std::is_same_v<T, int> ? "not an integer" : "not a number";
    return false;
  }
  if constexpr (std::is_same_v<T, double>)
    if (!std::isfinite(v)) {
      if (problem) *problem = "not a finite number";
      return false;
    }
  value = v;
  return true;
}

}  // namespace

bool parseOption(std::string_view text, bool& value, std::string* problem) {
  if (text == "true" || text == "True" || text == "1" || text == "yes") value = true;
  else if (text == "false" || text == "False" || text == "0" || text == "no") value = false;
  else {
    if (problem) *problem = "must be true or false";
    return false;
  }
  return true;
}
bool parseOption(std::string_view text, int& value, std::string* problem) { return parseNumber(text, value, problem); }
bool parseOption(std::string_view text, double& value, std::string* problem) {
  return parseNumber(text, value, problem);
}
bool parseOption(std::string_view text, std::string& value, std::string*) {
  value = std::string(text);
  return true;
}

}  // namespace rgbd_people
