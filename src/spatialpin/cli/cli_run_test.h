#pragma once

// Test support: the built `spatialpin` binary run as a user runs it, or as a
// child process a test talks to, signals or kills while it runs.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "spatialpin/util/file_bytes.h"

namespace spatialpin::testing {

struct CliResult {
  int code = -1;  // exit code; -1 when it did not exit normally
  std::string out, err;
};

inline std::string Quote(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// Runs `spatialpin <args>` through the shell; its stdout and stderr are
// captured in files in `scratch`. `launcher` goes before the binary (limits:
// "ulimit -v N && timeout 60 ").
inline CliResult RunCli(const std::string& args, const std::filesystem::path& scratch, const std::string& launcher = "") {
  static int counter = 0;
  const auto out = scratch / ("cli_" + std::to_string(counter) + ".out");
  const auto err = scratch / ("cli_" + std::to_string(counter++) + ".err");
  const std::string cmd = launcher + Quote(SPATIALPIN_CLI) + " " + args + " >" + Quote(out) + " 2>" + Quote(err);
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFileBytes(out);
  r.err = ReadFileBytes(err);
  return r;
}

// `spatialpin <args>` as a child process: stdout on a pipe, stderr to a file.
// Killed (SIGKILL) and reaped on destruction if still running.
class CliProcess {
 public:
  CliProcess(const std::vector<std::string>& args, const std::filesystem::path& stderr_file) {
    int fds[2];
    if (::pipe(fds) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], STDOUT_FILENO);
      const int err = ::open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (err >= 0) ::dup2(err, STDERR_FILENO);
      ::close(fds[0]);
      std::vector<char*> argv{const_cast<char*>(SPATIALPIN_CLI)};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(SPATIALPIN_CLI, argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    out_ = fds[0];
  }
  ~CliProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      Wait();
    }
    if (out_ >= 0) ::close(out_);
  }
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;

  bool started() const { return pid_ > 0; }
  void Signal(int signal) const { ::kill(pid_, signal); }

  // The next stdout line; "" when the process closed it or printed nothing
  // for `timeout_ms`.
  std::string ReadLine(int timeout_ms = 60000) {
    for (;;) {
      if (const size_t nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      pollfd p{out_, POLLIN, 0};
      if (::poll(&p, 1, timeout_ms) <= 0) return "";
      char chunk[4096];
      const ssize_t n = ::read(out_, chunk, sizeof chunk);
      if (n <= 0) return "";
      buffer_.append(chunk, static_cast<size_t>(n));
    }
  }

  // Waits for the exit: its code, or -signal when a signal ended it.
  int Wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    exited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  bool exited_ = false;
  std::string buffer_;
};

}  // namespace spatialpin::testing
