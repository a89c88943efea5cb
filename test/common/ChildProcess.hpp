#pragma once
// A program run in a child process for a test, its stdout and stderr in a log file. Ended
// when the object goes: SIGINT, then SIGKILL if it is still there after 2 s.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

namespace startest {

class ChildProcess {
 public:
  ChildProcess(std::vector<std::string> argv, std::string log) : log_(std::move(log)) {
    // Emptied here, not only in the child: a caller that reads the log at once must not see
    // an earlier run's.
    std::ofstream(log_, std::ios::trunc).flush();
    pid_ = fork();
    if (pid_ == 0) {
      if (!freopen(log_.c_str(), "w", stdout) || !freopen(log_.c_str(), "a", stderr)) _exit(126);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ <= 0) return;
    interrupt();
    if (wait(std::chrono::seconds(2)) >= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }

  // The exit code (128 + signal if a signal ended it), or -1 when it did not end within `bound`.
  int wait(std::chrono::milliseconds bound) {
    const auto until = std::chrono::steady_clock::now() + bound;
    int status = 0;
    do {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (std::chrono::steady_clock::now() < until);
    return -1;
  }
  void interrupt() {
    if (pid_ > 0) kill(pid_, SIGINT);
  }
  bool alive() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }
  pid_t pid() const { return pid_; }
  const std::string& logFile() const { return log_; }
  // Polls the log until it holds `text`; false if it did not within `bound`.
  bool waitForOutput(const std::string& text, std::chrono::milliseconds bound) const {
    const auto until = std::chrono::steady_clock::now() + bound;
    do {
      if (output().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (std::chrono::steady_clock::now() < until);
    return false;
  }
  std::string output() const {
    std::ifstream f(log_);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  }

 private:
  pid_t pid_ = -1;
  std::string log_;
};

}  // namespace startest
