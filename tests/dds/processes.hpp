#pragma once
// Process helpers of the multi-process tests (launch_test.cpp, robustness_test.cpp): run the
// `binn` CLI, spawn a service with its output in a log, wait on logs and exits, read files.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "test_domain.hpp"

extern char** environ;

namespace binn_test {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Result {
  int code{-1};
  std::string out;
};

// A shell command line; its exit code and its stdout and stderr together.
inline Result run_shell(const std::string& cmd) {
  Result r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// `binn ARGS`.
inline Result run(const std::string& args) { return run_shell(std::string(BINN_EXE) + " " + args); }

inline bool services_left(int domain) {
  const std::string cmd = "pgrep -f 'binn-(world|robot) .*--domain " + std::to_string(domain) + "( |$)' > /dev/null";
  return std::system(cmd.c_str()) == 0;
}

inline pid_t spawn_logged(const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Waits (polling the log, at most `limit`) for `text`; returns the seconds it took or -1.
inline double wait_for_log(const fs::path& log, const std::string& text, std::chrono::seconds limit) {
  const auto t0 = Clock::now();
  while (Clock::now() - t0 < limit) {
    if (slurp(log).find(text) != std::string::npos) return std::chrono::duration<double>(Clock::now() - t0).count();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

inline int wait_exit(pid_t pid, std::chrono::seconds limit) {
  const auto t0 = Clock::now();
  int st = 0;
  while (Clock::now() - t0 < limit) {
    if (waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return -1;
}

// An empty folder under the temp directory (removed first if it exists).
inline fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

#ifdef BINN_SCENARIOS
// swap.yaml slowed down for tests that kill a process mid-run: both robots at 0.25 m/s (the
// swap takes about 16 s of simulated time), time.max `max_s`; written into `dir`.
inline std::string slow_swap(const fs::path& dir, const std::string& name, int max_s) {
  std::string text = slurp(fs::path(BINN_SCENARIOS) / "swap.yaml");
  for (auto sp = text.find("speed: 1.0"); sp != std::string::npos; sp = text.find("speed: 1.0")) text.replace(sp, 10, "speed: 0.25");
  const auto at = text.find("max: 40");
  if (at == std::string::npos) throw std::runtime_error("swap.yaml: no 'max: 40' to replace");
  text.replace(at, 7, "max: " + std::to_string(max_s));
  const std::string file = (dir / name).string();
  std::ofstream(file) << text;
  return file;
}
#endif

inline nlohmann::json read_json(const fs::path& file) {
  std::ifstream f(file);
  return nlohmann::json::parse(f);
}

}  // namespace binn_test
