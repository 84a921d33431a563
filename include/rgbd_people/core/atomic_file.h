// Writing results so that an interrupted or failed run never leaves a half-written file.
#pragma once

#include <fstream>
#include <string>

namespace rgbd_people {

/// A file written under a temporary name beside its final path (`<path>.tmp-<pid>-<n><ext>`, the
/// extension kept so that OpenCV picks the right encoder) and renamed onto the final path by
/// `commit()`. If `commit()` is never called (an error, an exception) the temporary file is removed
/// and whatever was at the final path before is untouched.
class AtomicFile {
 public:
  /// Creates the parent folder when missing. Throws Error(path, ...) when it cannot.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The temporary path to write to (for writers that open files themselves, e.g. OpenCV).
  const std::string& tempPath() const { return temp_path_; }
  const std::string& path() const { return path_; }
  /// A stream on the temporary path, opened on first use (binary mode).
  std::ofstream& stream();
  /// Writes `line` and a newline to stream(); throws Error(path, ...) when the write fails.
  void writeLine(const std::string& line);
  /// Flushes, closes and renames onto the final path. Throws Error(path, ...) when writing failed.
  void commit();
  bool committed() const { return committed_; }

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

/// A folder written under a temporary name beside its final path (`<folder>.tmp-<pid>`) and moved
/// onto it by `commit()`: the folder appears whole or not at all, and a re-run replaces the earlier
/// run's folder instead of mixing the two. Without `replace_other`, an existing folder is replaced
/// only when it is empty or holds `marker` (a file this project writes into every such folder; for
/// a recording its recording.yaml); anything else is refused with Error(folder, "exists and is not
/// <what> ..."). If `commit()` is never called the temporary folder is removed and the old one stays.
class AtomicFolder {
 public:
  /// Checks the final path and creates the temporary folder. Throws Error(folder, ...).
  AtomicFolder(std::string folder, std::string marker, std::string what, bool replace_other = false);
  ~AtomicFolder();
  AtomicFolder(const AtomicFolder&) = delete;
  AtomicFolder& operator=(const AtomicFolder&) = delete;

  /// The temporary folder to write into.
  const std::string& tempPath() const { return temp_; }
  const std::string& path() const { return folder_; }
  /// Writes the marker (an empty file, unless the temporary folder already holds it), moves an
  /// existing folder aside, moves the new one into place and removes the old. Throws Error(folder, ...).
  void commit();
  bool committed() const { return committed_; }

 private:
  void refuseOther() const;
  std::string folder_, temp_, marker_, what_;
  bool replace_other_ = false;
  bool committed_ = false;
};

/// Writes `content` to `path` atomically.
void writeFileAtomic(const std::string& path, const std::string& content);
/// Reads a whole file; throws Error(path, "cannot open ...") / ("read error").
std::string readFile(const std::string& path);
/// The same into `out`, reusing its capacity (for readers that stream many files).
void readFileInto(const std::string& path, std::string& out);

}  // namespace rgbd_people
