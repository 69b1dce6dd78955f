#pragma once
// Runs the `holdfast` program (HOLDFAST_EXE) the way a user's shell does, for the command tests.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace holdfast::test {

struct ProgramRun {
  int exit_code = -1;  ///< -1 when the program did not exit normally
  std::string out;     ///< standard output
  std::string err;     ///< standard error
  std::string all;     ///< both, standard output first
};

/// Runs `holdfast ARGUMENTS` (split as a shell would split them) and collects its output.
inline ProgramRun run_holdfast(const std::string& arguments) {
  char err_path[] = "/tmp/holdfast_test_stderr_XXXXXX";
  const int fd = ::mkstemp(err_path);
  if (fd >= 0) ::close(fd);
  const std::string command =
      std::string("'") + HOLDFAST_EXE + "' " + arguments + " 2>'" + err_path + "'";
  ProgramRun result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe != nullptr) {
    std::array<char, 4096> buffer{};
    std::size_t n = 0;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
      result.out.append(buffer.data(), n);
    }
    const int status = pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::ifstream err_file(err_path);
  std::stringstream err_text;
  err_text << err_file.rdbuf();
  result.err = err_text.str();
  std::remove(err_path);
  result.all = result.out + result.err;
  return result;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace holdfast::test
