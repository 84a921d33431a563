// Internal to the io room: splitting a text file into lines for the line-oriented readers.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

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

}  // namespace rgbd_people::io_detail
