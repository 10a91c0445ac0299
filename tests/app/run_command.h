#pragma once
// Test helper: runs a shell command and captures its stdout, stderr and exit code.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace aotrack::test {

struct CommandOutput {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline CommandOutput run_command(const std::string& cmd) {
  // A file of its own per call: ctest runs test processes in parallel.
  std::string err_path = ::testing::TempDir() + "aotrack_cmd_stderr_XXXXXX";
  const int fd = ::mkstemp(err_path.data());
  if (fd >= 0) ::close(fd);
  CommandOutput r;
  FILE* p = ::popen((cmd + " 2>" + err_path).c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_path);
  std::stringstream ss;
  ss << e.rdbuf();
  r.err = ss.str();
  std::remove(err_path.c_str());
  return r;
}

}  // namespace aotrack::test
