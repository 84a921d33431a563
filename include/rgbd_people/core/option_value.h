// The text form of option values, for the options structs' `visit()` lists (detect/options.h and the
// other rooms' options.h). YAML config files, --set, ROS parameters and `config dump` all convert
// through these functions, so that a value is written and read the same way everywhere.
//
// Value types a `visit()` list may hold: bool, int, double, std::string, an enumeration with
// EnumNames (parsed and printed by name), and NumberList<N> (a fixed number of finite numbers, or
// none).
#pragma once

#include <array>
#include <cstddef>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace rgbd_people {

/// Names of an enumeration's values. Specialise it next to the enumeration:
///
///     enum class GroundMode { Auto, Locked };
///     template <> struct EnumNames<GroundMode> {
///       static constexpr std::pair<GroundMode, const char*> values[] = {
///           {GroundMode::Auto, "auto"}, {GroundMode::Locked, "locked"}};
///     };
template <class E>
struct EnumNames;

/// True for an enumeration with EnumNames.
template <class E, class = void>
struct HasEnumNames : std::false_type {};
template <class E>
struct HasEnumNames<E, std::void_t<decltype(EnumNames<E>::values)>> : std::true_type {};

/// The name of an enumeration value ("?" for a value without one).
template <class E>
const char* enumName(E value) {
  for (const auto& entry : EnumNames<E>::values)
    if (entry.first == value) return entry.second;
  return "?";
}

/// The value named `name`; false (out unchanged) for an unknown name.
template <class E>
bool enumFromName(std::string_view name, E& out) {
  for (const auto& entry : EnumNames<E>::values)
    if (name == entry.second) {
      out = entry.first;
      return true;
    }
  return false;
}

/// Every name, separated by `separator`, the last two by `last` when given: "auto, locked, fixed"
/// or, with last " or ", "auto, locked or fixed".
template <class E>
std::string enumChoices(const char* separator = ", ", const char* last = nullptr) {
  std::string out;
  const std::size_t n = std::size(EnumNames<E>::values);
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += (last && i + 1 == n) ? last : separator;
    out += EnumNames<E>::values[i].second;
  }
  return out;
}

/// A fixed number of finite numbers (e.g. the a,b,c,d of a plane), or none. Text form: the numbers
/// separated by commas and/or blanks; the empty text is none.
template <std::size_t N>
using NumberList = std::optional<std::array<double, N>>;

/// Parses exactly `count` finite numbers separated by commas and/or blanks into `out`. Returns the
/// empty string on success, else the problem ("expected 4 numbers, got 3", "\"x\" is not a finite
/// number", "trailing comma in ...").
std::string parseNumbers(std::string_view text, std::size_t count, double* out);
/// The numbers joined by ",", each with up to 15 significant digits.
std::string formatNumbers(const double* values, std::size_t count);

// ---- one value <-> text ----------------------------------------------------------------------

std::string formatOption(bool value);
std::string formatOption(int value);
std::string formatOption(double value);  ///< up to 15 significant digits
std::string formatOption(const std::string& value);
template <class E, std::enable_if_t<HasEnumNames<E>::value, int> = 0>
std::string formatOption(E value) {
  return enumName(value);
}
template <std::size_t N>
std::string formatOption(const NumberList<N>& value) {
  return value ? formatNumbers(value->data(), N) : std::string();
}

/// Parses `text` into `value`; on failure returns false with `value` unchanged and, when `problem` is
/// given, what is wrong ("must be one of auto, locked", "expected 4 numbers, got 3"). bool takes
/// true/false/yes/no/1/0; numbers must be finite and use all of the text.
bool parseOption(std::string_view text, bool& value, std::string* problem = nullptr);
bool parseOption(std::string_view text, int& value, std::string* problem = nullptr);
bool parseOption(std::string_view text, double& value, std::string* problem = nullptr);
bool parseOption(std::string_view text, std::string& value, std::string* problem = nullptr);
template <class E, std::enable_if_t<HasEnumNames<E>::value, int> = 0>
bool parseOption(std::string_view text, E& value, std::string* problem = nullptr) {
  if (enumFromName(text, value)) return true;
  if (problem) *problem = "must be " + enumChoices<E>(", ", " or ");
  return false;
}
template <std::size_t N>
bool parseOption(std::string_view text, NumberList<N>& value, std::string* problem = nullptr) {
  if (text.find_first_not_of(" \t") == std::string_view::npos) {
    value.reset();
    return true;
  }
  std::array<double, N> numbers{};
  const std::string why = parseNumbers(text, N, numbers.data());
  if (!why.empty()) {
    if (problem) *problem = why;
    return false;
  }
  value = numbers;
  return true;
}

/// The type's name in config dumps and docs/parameters.md: "bool", "int", "double", "string",
/// "enum", "N numbers".
template <class T>
std::string optionTypeName() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_same_v<T, int>) return "int";
  else if constexpr (std::is_same_v<T, double>) return "double";
  else if constexpr (std::is_same_v<T, std::string>) return "string";
  else if constexpr (std::is_enum_v<T>) return "enum";
  else return std::to_string(std::tuple_size_v<typename T::value_type>) + " numbers";
}

/// Sets the member `key` of an options struct from its text form, through the struct's visit() list.
/// Returns false, with `problem` set when given, for an unknown key ("unknown parameter") or a value
/// its type does not take.
namespace option_detail {
struct TextSetter {
  TextSetter(std::string_view k, std::string_view t) : key(k), text(t) {}
  std::string_view key, text;
  bool found = false, ok = false;
  std::string problem;
  template <class T>
  void operator()(const char* name, T& value, const char*, const char*, const char*) {
    if (found || key != name) return;
    found = true;
    ok = parseOption(text, value, &problem);
  }
};
}  // namespace option_detail

template <class Options>
bool setOptionText(Options& options, std::string_view key, std::string_view text, std::string* problem = nullptr) {
  option_detail::TextSetter setter{key, text};
  options.visit(setter);
  if (!setter.found) setter.problem = "unknown parameter";
  if (!setter.ok && problem) *problem = setter.problem;
  return setter.ok;
}

/// Throws Error(section, "<key>: '<text>': <problem>").
[[noreturn]] void throwOptionError(const std::string& section, std::string_view key, std::string_view text,
                                   const std::string& problem);

/// setOptionText that throws Error(section, "<key>: <problem>") (one line) instead of returning false:
/// for values given as text by a user (a command-line flag) or a test.
template <class Options>
void setOption(Options& options, const std::string& section, std::string_view key, std::string_view text) {
  std::string problem;
  if (!setOptionText(options, key, text, &problem)) throwOptionError(section, key, text, problem);
}

}  // namespace rgbd_people
