// rgbd_people: the one error type the library throws for bad input.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace rgbd_people {

/// Thrown for bad input: a missing, unreadable, truncated or malformed file, invalid values
/// (NaN/Inf where a number is required, zero or negative intrinsics), an empty folder.
///
/// `what()` is always one line of the form "<source>: <problem>", where <source> names the file
/// (or the in-memory buffer / option) that was being read. Command-line tools print exactly that
/// line and exit non-zero.
class Error : public std::runtime_error {
 public:
  Error(std::string source, std::string problem);

  /// The file, folder or option the problem was found in (may be empty).
  const std::string& source() const noexcept { return source_; }
  /// The problem alone, without the source.
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string source_;
  std::string problem_;
};

/// A piece of input text fit to quote in a one-line message: at most `max_len` characters,
/// control and non-ASCII bytes shown as '?', "..." appended when cut.
std::string printableExcerpt(std::string_view text, std::size_t max_len = 40);

/// Throws Error(source, problem) when `condition` is false.
inline void require(bool condition, const std::string& source, const std::string& problem) {
  if (!condition) throw Error(source, problem);
}

}  // namespace rgbd_people
