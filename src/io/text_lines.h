// Internal to the io room: splitting a text file into lines and words for the text readers, and
// exact float text for the writers.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace rgbd_people::io_detail {

/// Calls fn(line_number, line) for each line of `text` that is not blank (spaces and tabs only).
/// Lines are numbered from 1 counting blank ones; a trailing '\r' (CRLF files) is removed; a last
/// line without '\n' counts.
template <class Fn>
void forEachNonBlankLine(std::string_view text, Fn&& fn) {
  std::size_t start = 0, line_no = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++line_no;
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    fn(line_no, std::string(line));
  }
}

/// The words of a line, separated by spaces, tabs or '\r', into `out` (cleared first; a reader that
/// splits many lines reuses one vector).
inline void splitWords(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

/// The words of a header line, separated by spaces, tabs or '\r'.
inline std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> words;
  splitWords(line, words);
  return words;
}

/// `text` without leading and trailing spaces, tabs and '\r' (a header comment's text).
inline std::string_view trimmed(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
  return text;
}

/// A header comment's text (what follows its keyword or '#' on the line): a carriage return inside it
/// becomes a space, so that every comment read can be written again on one line, and the ends are
/// trimmed (a CRLF ending included).
inline std::string commentText(std::string_view raw) {
  std::string text(raw);
  std::replace(text.begin(), text.end(), '\r', ' ');
  return std::string(trimmed(text));
}

/// The shortest text that reads back as exactly `v` ("nan" for NaN).
inline std::string shortestFloat(float v) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  return std::string(buf, end);
}

}  // namespace rgbd_people::io_detail
