#include "rgbd_people/core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "rgbd_people/core/error.h"

namespace fs = std::filesystem;

namespace rgbd_people {

namespace {
std::atomic<unsigned> counter{0};
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw Error("output", "empty output path");
  const fs::path p(path_);
  std::error_code ec;
  if (p.has_parent_path() && !fs::exists(p.parent_path(), ec)) {
    fs::create_directories(p.parent_path(), ec);
    if (ec) throw Error(path_, "cannot create folder " + p.parent_path().string() + ": " + ec.message());
  }
  if (fs::is_directory(p, ec)) throw Error(path_, "is a folder, not a file");
  std::ostringstream tmp;
  tmp << (p.parent_path() / p.stem()).string() << ".tmp-" << ::getpid() << "-" << counter++ << p.extension().string();
  temp_path_ = tmp.str();
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (stream_.is_open()) stream_.close();
  std::error_code ec;
  fs::remove(temp_path_, ec);
}

std::ofstream& AtomicFile::stream() {
  if (!stream_.is_open()) {
    stream_.open(temp_path_, std::ios::binary | std::ios::trunc);
    if (!stream_) throw Error(path_, std::string("cannot write: ") + std::strerror(errno));
  }
  return stream_;
}

void AtomicFile::writeLine(const std::string& line) {
  std::ofstream& out = stream();
  out.write(line.data(), static_cast<std::streamsize>(line.size()));
  out.put('\n');
  if (!out) throw Error(path_, "write error on " + temp_path_ + " (disk full?)");
}

void AtomicFile::commit() {
  if (committed_) return;
  if (stream_.is_open()) {
    stream_.flush();
    const bool ok = static_cast<bool>(stream_);
    stream_.close();
    if (!ok) throw Error(path_, "write failed (disk full?)");
  }
  std::error_code ec;
  if (!fs::exists(temp_path_, ec)) throw Error(path_, "nothing was written");
  fs::rename(temp_path_, path_, ec);
  if (ec) throw Error(path_, "cannot rename the finished file into place: " + ec.message());
  committed_ = true;
}

AtomicFolder::AtomicFolder(std::string folder, std::string marker, std::string what, bool replace_other)
    : folder_(std::move(folder)), marker_(std::move(marker)), what_(std::move(what)), replace_other_(replace_other) {
  if (folder_.empty()) throw Error("output", "empty output folder");
  while (folder_.size() > 1 && folder_.back() == '/') folder_.pop_back();
  if (!replace_other_) refuseOther();
  temp_ = folder_ + ".tmp-" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(temp_, ec);
  fs::create_directories(temp_, ec);
  if (ec) throw Error(folder_, "cannot create the folder: " + ec.message());
}

AtomicFolder::~AtomicFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(temp_, ec);
}

void AtomicFolder::refuseOther() const {
  std::error_code ec;
  if (!fs::exists(folder_, ec)) return;
  if (!fs::is_directory(folder_, ec)) throw Error(folder_, "exists and is not a folder: not replaced");
  if (fs::is_regular_file(fs::path(folder_) / marker_, ec) || fs::is_empty(folder_, ec)) return;
  throw Error(folder_, "exists and is not " + what_ + " (no " + marker_ +
                           "): not replaced; remove it, choose another folder or use --force");
}

void AtomicFolder::commit() {
  if (committed_) return;
  std::error_code ec;
  const fs::path marker = fs::path(temp_) / marker_;
  if (!fs::exists(marker, ec)) writeFileAtomic(marker.string(), "");
  if (!replace_other_) refuseOther();  // again: something may have appeared meanwhile
  // An existing folder is set aside first and removed only once the new one is in place.
  const std::string old = folder_ + ".old-" + std::to_string(::getpid());
  const bool had_old = fs::exists(folder_, ec);
  if (had_old) {
    fs::remove_all(old, ec);
    fs::rename(folder_, old, ec);
    if (ec) throw Error(folder_, "cannot replace the existing folder: " + ec.message());
  }
  fs::rename(temp_, folder_, ec);
  if (ec) {
    std::error_code ignored;
    if (had_old) fs::rename(old, folder_, ignored);
    throw Error(folder_, "cannot move the finished folder into place: " + ec.message());
  }
  if (had_old) fs::remove_all(old, ec);
  committed_ = true;
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  f.commit();
}

std::string readFile(const std::string& path) {
  std::string out;
  readFileInto(path, out);
  return out;
}

void readFileInto(const std::string& path, std::string& out) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path, "no such file");
  if (fs::is_directory(path, ec)) throw Error(path, "is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, std::string("cannot open: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(path, "cannot tell the file size");
  in.seekg(0, std::ios::beg);
  out.resize(static_cast<std::size_t>(size));
  in.read(out.data(), size);
  if (in.gcount() != size) throw Error(path, "read error (file shrank while reading?)");
}

}  // namespace rgbd_people
