#pragma once
// Runs the built programs (star-deploy, star-kinematics, myp-sim-node) as a user does, with a
// given environment, arguments of any bytes and a given stdin; stdout and stderr apart.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace startest {

struct ProgramRun {
  int code = -1;    // exit code, 128 + signal when a signal ended it, -1 if it did not end
  std::string out;  // stdout
  std::string err;  // stderr
  std::string all() const { return out + err; }
};

// Files named after the running test: ctest runs the tests of this label in parallel.
inline std::string scratch(const std::string& name) {
  const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "/robustness_" + t->test_suite_name() + "_" + t->name() + "_" +
         name;
}

inline std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

inline std::string writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

// The environment of a user who sourced env-star.sh; `changes` set (value) or unset (nullopt)
// variables on top, e.g. {"ROS_MASTER_URI", std::nullopt}.
inline std::map<std::string, std::optional<std::string>> starEnvironment() {
  return {{"STAR_PLUGIN_PATH", std::string(STAR_BUILD_LIB_DIR)},
          {"STAR_CFG_PATH",
           std::string(STAR_SOURCE_DIR "/cfg:" STAR_SOURCE_DIR "/urdf:") + ::testing::TempDir()}};
}

inline ProgramRun runProgram(const std::vector<std::string>& argv,
                             std::map<std::string, std::optional<std::string>> env = {},
                             const std::string& stdinText = "",
                             std::chrono::seconds bound = std::chrono::seconds(120)) {
  for (const auto& [k, v] : starEnvironment())
    if (!env.count(k)) env[k] = v;
  const std::string in = writeFile(scratch("stdin"), stdinText);
  const std::string out = scratch("stdout"), err = scratch("stderr");
  const pid_t pid = fork();
  if (pid == 0) {
    for (const auto& [k, v] : env) {
      if (v)
        setenv(k.c_str(), v->c_str(), 1);
      else
        unsetenv(k.c_str());
    }
    const int i = open(in.c_str(), O_RDONLY),
              o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
              e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (i < 0 || o < 0 || e < 0 || dup2(i, 0) < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0) _exit(126);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  ProgramRun r;
  const auto until = std::chrono::steady_clock::now() + bound;
  int status = 0;
  for (;;) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    if (std::chrono::steady_clock::now() > until) {  // a hang is a failure, not a stuck suite
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  r.out = readFile(out);
  r.err = readFile(err);
  return r;
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  size_t at = 0;
  while (at < text.size()) {
    const size_t end = text.find('\n', at);
    out.push_back(text.substr(at, end == std::string::npos ? std::string::npos : end - at));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return out;
}

}  // namespace startest
