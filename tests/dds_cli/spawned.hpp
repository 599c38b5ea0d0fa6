// A process of the real binary that a test can signal (run_cli only waits), with optional extra
// environment variables and an optional command prefix (e.g. `ip netns exec NS`). Killed if still
// running when destroyed.
#pragma once

#include "run_cli.hpp"
#include "../support/files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace auvgrav::test {

class Spawned {
 public:
  /// Runs AUVGRAV_BIN args (after `prefix`, whose first element is the program, when given).
  Spawned(const std::vector<std::string>& args, const std::string& out_file, const std::string& err_file,
          const std::vector<std::pair<std::string, std::string>>& env = {},
          const std::vector<std::string>& prefix = {})
      : out_(out_file), err_(err_file) {
    std::vector<std::string> all = prefix;
    all.push_back(AUVGRAV_BIN);
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      const int o = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int n = ::open("/dev/null", O_RDONLY);
      if (o < 0 || e < 0 || n < 0) _exit(126);
      dup2(o, 1);
      dup2(e, 2);
      dup2(n, 0);
      for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
      execvp(all[0].c_str(), argv.data());
      _exit(127);
    }
  }
  ~Spawned() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  Spawned(const Spawned&) = delete;
  Spawned& operator=(const Spawned&) = delete;
  void signal(int sig) const { ::kill(pid_, sig); }
  /// Waits (at most timeout, then SIGKILL) and returns the result as run_cli does.
  CliResult wait(std::chrono::seconds timeout = std::chrono::seconds(300)) {
    int status = 0;
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!done_) {
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        done_ = true;
        break;
      }
      if (std::chrono::steady_clock::now() > until) ::kill(pid_, SIGKILL);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (done_ && !have_) {
      result_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      result_.out = slurp(out_);
      result_.err = slurp(err_);
      have_ = true;
    }
    return result_;
  }

 private:
  pid_t pid_ = -1;
  bool done_ = false, have_ = false;
  std::string out_, err_;
  CliResult result_;
};

}  // namespace auvgrav::test
