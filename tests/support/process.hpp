#pragma once
// Runs a program and captures its exit status, stdout and stderr (for CLI tests).
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ossa::test {

struct ProcessResult {
  bool exited = false;     ///< false: killed by a signal
  int status = -1;         ///< exit status when exited, else the signal number
  std::string out, err;
  long max_rss_kb = 0;     ///< peak resident set of the child
  /// stderr split into lines (without the newline).
  std::vector<std::string> errLines() const {
    std::vector<std::string> lines;
    std::stringstream ss(err);
    for (std::string l; std::getline(ss, l);) lines.push_back(l);
    return lines;
  }
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

/// Runs `args` (args[0] is the program) with a timeout in seconds (SIGKILL after it).
inline ProcessResult run(const std::vector<std::string>& args, int timeout_s = 120) {
  ProcessResult r;
  char out_tpl[] = "/tmp/ossa_test_outXXXXXX", err_tpl[] = "/tmp/ossa_test_errXXXXXX";
  const int out_fd = mkstemp(out_tpl), err_fd = mkstemp(err_tpl);
  if (out_fd < 0 || err_fd < 0) return r;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    alarm(static_cast<unsigned>(timeout_s));
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  r.max_rss_kb = ru.ru_maxrss;
  r.exited = WIFEXITED(status);
  r.status = r.exited ? WEXITSTATUS(status) : WTERMSIG(status);
  close(out_fd);
  close(err_fd);
  r.out = slurp(out_tpl);
  r.err = slurp(err_tpl);
  std::remove(out_tpl);
  std::remove(err_tpl);
  return r;
}

}  // namespace ossa::test
