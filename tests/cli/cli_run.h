// Runs the rgbd-people tool for the CLI tests: stdout, stderr and the exit status of one invocation.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace rgbd_people::test {

struct CliRun {
  int status = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// `RGBDP_CLI args`, stderr captured through a temporary file.
inline CliRun runCli(const std::string& args) {
  const std::string err_file =
      std::filesystem::temp_directory_path().string() + "/rgbdp_cli_err_" + std::to_string(::getpid());
  const std::string cmd = std::string(RGBDP_CLI) + " " + args + " 2>" + err_file;
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  std::filesystem::remove(err_file);
  return r;
}

/// The run failed with exit status 1 and one line on stderr, "rgbd-people: error: ..." containing
/// `needle` (the README's rule for bad input); `args` names the invocation in the failure message.
inline void expectOneLineError(const CliRun& r, const std::string& args, const std::string& needle) {
  EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("rgbd-people: error: ", 0), 0u) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
}

}  // namespace rgbd_people::test
