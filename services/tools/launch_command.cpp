#include "launch_command.hpp"

#include <signal.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <cerrno>
#include <cstring>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "binn/dds/participant.hpp"
#include "binn/service/files.hpp"
#include "binn/scenario/scenario.hpp"
#include "run_pictures.hpp"

namespace binn::tools {
namespace {

// A folder of its own under the temporary directory, removed with everything in it at the end.
class TempFolder {
 public:
  explicit TempFolder(const std::string& prefix) {
    std::string t = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
    if (!mkdtemp(t.data())) throw RunFolderError("a temporary folder " + t + ": " + std::strerror(errno));
    path = t;
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  std::string path;
};

// The run went as its scenario states: every check passed, or held as a stated deviation.
bool held(int code) { return code == 0 || code == scenario::kExitDeviation; }

volatile sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }


// A service executable: $ENV where set, else NAME beside this executable (an installed
// prefix's bin/, or the build tree's bin/: no build path is compiled in).
std::string service_executable(const char* env, const char* name) {
  if (const char* e = std::getenv(env); e && *e) return e;
  const std::filesystem::path p = dds::executable_dir() / name;
  if (!std::filesystem::exists(p))
    throw MissingExecutableError(std::string(name) + " not found: looked for " + p.string() + " (beside this binn); set " +
                                 env + " to its path");
  return p.string();
}

// `inherit_fd` (>= 0): a close-on-exec descriptor the child keeps open across exec.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log, int inherit_fd = -1) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);  // own process group: a Ctrl-C reaches the launcher, which stops the children
    // The children die with the launcher, even when it is killed with SIGKILL and cannot stop
    // them: the kernel sends them SIGTERM (they end as on Ctrl-C). A launcher gone before
    // this line: the child is an orphan already and ends.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    if (inherit_fd >= 0) fcntl(inherit_fd, F_SETFD, 0);
    if (!log.empty()) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd < 0) {
        std::fprintf(stderr, "binn launch: cannot write %s: %s\n", log.c_str(), std::strerror(errno));
        _exit(127);
      }
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    std::fprintf(stderr, "binn launch: cannot run %s\n", a[0]);
    _exit(127);
  }
  return pid;
}

// Stops the processes still running (SIGTERM, then SIGKILL after 5 s). Returns whether one of
// them ended by a signal, leaving shared-memory segments behind; `statuses` (if given) gets each
// one's wait status, in order (0 for one that had ended before).
bool stop_all(std::vector<pid_t>& pids, std::vector<int>* statuses = nullptr) {
  bool signalled = false;
  if (statuses) statuses->assign(pids.size(), 0);
  for (const pid_t p : pids)
    if (p > 0) kill(p, SIGTERM);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (std::size_t i = 0; i < pids.size(); ++i) {
    pid_t& p = pids[i];
    while (p > 0) {
      int st = 0;
      if (waitpid(p, &st, WNOHANG) == p) {
        signalled = signalled || WIFSIGNALED(st);
        if (statuses) (*statuses)[i] = st;
        p = -1;
        break;
      }
      if (std::chrono::steady_clock::now() > end) {
        signalled = true;
        kill(p, SIGKILL);
        waitpid(p, &st, 0);
        if (statuses) (*statuses)[i] = st;
        p = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  return signalled;
}

// A process killed by a signal cannot remove its Fast DDS shared-memory segments
// (/dev/shm/fastrtps_*); `fastdds shm clean` removes every segment no live process holds.
void clean_shared_memory() {
  const int rc = std::system("fastdds shm clean > /dev/null 2>&1");
  if (rc != 0) spdlog::warn("launch: 'fastdds shm clean' failed (exit {}): stale segments may remain in /dev/shm", rc);
  else std::printf("binn launch: cleaned the shared-memory segments of the processes that were killed\n");
}

// How a child ended, for the log: "exit N" or "signal N (NAME)".
std::string how_it_ended(int st) {
  if (WIFSIGNALED(st)) return "signal " + std::to_string(WTERMSIG(st)) + " (" + strsignal(WTERMSIG(st)) + ")";
  return "exit " + std::to_string(WEXITSTATUS(st));
}

// runs/NAME-YYYYmmdd-HHMMSS (local time), with -2, -3, ... if that exists already.
std::string default_run_folder(const std::string& name) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  const std::string base = "runs/" + name + "-" + stamp;
  std::string dir = base;
  for (int n = 2; std::filesystem::exists(dir); ++n) dir = base + "-" + std::to_string(n);
  return dir;
}

}  // namespace

void prepare_run_folder(const std::string& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(dir);
  if (fs::exists(p, ec) && !fs::is_directory(p, ec)) throw RunFolderError("--out " + dir + ": a file, not a folder");
  fs::create_directories(p, ec);
  if (ec) throw RunFolderError("--out " + dir + ": cannot create the folder: " + ec.message());
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(p, ec)) entries.push_back(e.path());
  if (ec) throw RunFolderError("--out " + dir + ": cannot read the folder: " + ec.message());
  if (!entries.empty()) {
    if (!force)
      throw RunFolderError("--out " + dir + ": not empty (" + std::to_string(entries.size()) + " entr" + (entries.size() == 1 ? "y" : "ies") +
                           ", e.g. " + entries.front().filename().string() +
                           "; an earlier run's?): choose another folder, or --force to empty it");
    for (const auto& e : entries) {
      fs::remove_all(e, ec);
      if (ec) throw RunFolderError("--out " + dir + ": --force could not remove " + e.string() + ": " + ec.message());
    }
  }
  // Writable: a file made and removed (a read-only folder or file system is refused here, not
  // after every service has started).
  const fs::path probe = p / ".binn-write-check";
  {
    std::ofstream f(probe);
    f << "x";
    f.close();
    if (!f) throw RunFolderError("--out " + dir + ": not writable: " + std::strerror(errno));
  }
  fs::remove(probe, ec);
}

namespace {

// DDS Security: --secure makes this run's credentials (its CA signs only this run's world,
// robots and observer); --security DIR takes a fleet's. Every identity the run needs is checked
// here, so that a bad folder stops the run before anything starts (exit 2). Adds --security to
// every process's arguments (`common`).
void setup_security(LaunchOptions& a, const scenario::Scenario& sc, std::optional<TempFolder>& temp_security,
                    std::vector<std::string>& common) {
  if (!a.secure) a.security = dds::security_dir(a.security);
  if (a.secure && !a.security.empty()) throw RunFolderError("--secure makes this run's credentials; --security DIR names a folder of them: give one");
  if (a.secure) {
    std::vector<std::string> ids;
    for (const auto& r : sc.robots) ids.push_back(r.id);
    if (a.out.empty()) a.security = (temp_security.emplace("binn-security-")).path;
    else a.security = (std::filesystem::path(a.out) / "security").string();
    dds::init_security(a.security, ids, 1, true);
  }
  if (!a.security.empty()) {
    dds::check_credentials(a.security, dds::Identity::world());
    for (const auto& r : sc.robots) dds::check_credentials(a.security, dds::Identity::robot_id(r.id));
    if (a.view_port >= 0 || a.record) dds::check_credentials(a.security, dds::Identity::observer());
    common.insert(common.end(), {"--security", std::filesystem::absolute(a.security).string()});
  }
}

// --view (and --record): binn view (this executable) on the run's domain before anything else,
// so that the page sees the run from its first tick; its URL once it listens.
struct View {
  pid_t pid{-1};
  std::string url;
};
View start_view(const LaunchOptions& a, const std::vector<std::string>& common) {
  View out;
  if (a.record && a.out.empty()) throw RunFolderError("--record writes the run folder's recording.jsonl: give --out (or leave the default)");
  if (a.view_port < 0 && !a.record) return out;
  pid_t& view = out.pid;
  std::string& view_url = out.url;
  std::error_code ec;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  const std::string view_log = !a.out.empty() ? (std::filesystem::path(a.out) / "view.log").string()
                                              : (std::filesystem::temp_directory_path() / ("binn-view-" + std::to_string(getpid()) + ".log")).string();
  std::vector<std::string> v{self, "view", "--port", std::to_string(std::max(0, a.view_port))};
  if (a.record) v.insert(v.end(), {"--record", (std::filesystem::path(a.out) / "recording.jsonl").string()});
  v.insert(v.end(), common.begin(), common.end());
  view = spawn(v, view_log);
  for (int i = 0; i < 600 && view_url.empty(); ++i) {  // 60 s at most: it listens once its DDS readers exist
    std::ifstream in(view_log);
    std::string line;
    while (std::getline(in, line))
      if (const auto at = line.find("http://"); at != std::string::npos) view_url = line.substr(at, line.find(' ', at) - at);
    int st = 0;
    if (view_url.empty() && waitpid(view, &st, WNOHANG) == view) {
      view = -1;
      break;
    }
    if (view_url.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (view_url.empty()) {
    std::vector<pid_t> v1{view};
    stop_all(v1);
    throw RunFolderError("--view: binn view did not start (its log: " + view_log + ")");
  }
  if (a.view_port >= 0) std::printf("binn launch: live view at %s (binn view on domain %d)\n", view_url.c_str(), a.domain);
  if (a.record) std::printf("binn launch: recording every topic to %s\n", (std::filesystem::path(a.out) / "recording.jsonl").c_str());
  std::fflush(stdout);
  return out;
}

// Pictures of the run (the world wrote summary.json unless it failed before the end); a
// failure turns a run that held into exit 3 (the run succeeded, its folder did not).
void draw_pictures(const std::string& out, int& code) {
  std::printf("binn launch: run folder %s\n", out.c_str());
  if (!std::filesystem::exists(std::filesystem::path(out) / "summary.json")) return;
  try {
    const RunPictures p = render_run(out);
    std::printf("binn launch: pictures: %s (and .svg), %zu landscape snapshot(s) landscape-*.png; redraw with binn render %s\n",
                p.files[1].c_str(), p.files.size() - 2, out.c_str());
  } catch (const std::exception& e) {
    spdlog::error("launch: could not draw the run's pictures: {}", e.what());
    if (held(code)) code = 3;
  }
}

// The page keeps the run's last state a while (--view-linger); then binn view is stopped. The
// recorder writes what arrived until SIGTERM, then flushes; its exit status says whether every
// write held (exit 3 and the reason in view.log when not).
void finish_view(const LaunchOptions& a, pid_t view, const std::string& view_url, int& code) {
  if (a.view_port >= 0 && !g_interrupted && a.view_linger > 0) {
    std::printf("binn launch: the run is over; the live view stays at %s for %.0f s (Ctrl-C ends it)\n", view_url.c_str(),
                a.view_linger);
    std::fflush(stdout);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.view_linger);
    while (!g_interrupted && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // The recorder writes what arrived until SIGTERM, then flushes; its exit status says whether
  // every write held (exit 3 and the reason in view.log when not).
  std::vector<pid_t> v1{view};
  std::vector<int> ended;
  stop_all(v1, &ended);
  const int st = ended[0];
  if (a.record && !(WIFEXITED(st) && WEXITSTATUS(st) == 0)) {
    spdlog::error("launch: the recording {} is incomplete: binn view ended with {} (its log: {})",
                  (std::filesystem::path(a.out) / "recording.jsonl").string(), how_it_ended(st),
                  (std::filesystem::path(a.out) / "view.log").string());
    if (held(code)) code = 3;
  }
}


// The run folder's summary.json (empty without a run folder).
std::filesystem::path summary_path(const LaunchOptions& a) {
  return a.out.empty() ? std::filesystem::path() : std::filesystem::path(a.out) / "summary.json";
}

// The launcher's children while the run lasts (issue 19: out of launch_scenario): it starts the
// robots and the world, reaps each child that ends, respawns a robot that dies before the run's
// end (--respawn), stops the run when one fails or on an interrupt, and at the end stops what
// is left. A robot that fails after the run's end (Fast DDS 2.9.1 can abort in its own
// participant teardown when many participants leave at once, docs/multi-robot.md) is reported,
// and the run's verdict stands.
class Supervisor {
 public:
  Supervisor(const LaunchOptions& a, std::filesystem::path summary_file, pid_t view)
      : a_(a), summary_file_(std::move(summary_file)), view_(view), started_(std::filesystem::file_time_type::clock::now()) {}

  void start_robot(const std::string& id, std::vector<std::string> argv) {
    robots_.push_back(spawn(argv, a_.log));
    robot_of_.push_back(id);
    robot_argv_.push_back(std::move(argv));
    respawns_.push_back(0);
  }
  /// The world, with a pipe on which it says when the run has ended (binn-world --end-fd).
  void start_world(std::vector<std::string> argv) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error(std::string("launch: pipe: ") + std::strerror(errno));
    end_pipe_ = fds[0];
    argv.insert(argv.end(), {"--end-fd", std::to_string(fds[1])});
    world_ = spawn(argv, a_.log, fds[1]);
    close(fds[1]);
  }
  ~Supervisor() {
    if (end_pipe_ >= 0) close(end_pipe_);
  }
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Until the world ends, a robot fails before the run's end, or an interrupt; the exit code.
  int supervise() {
    while (true) {
      int st = 0;
      const pid_t done = reap(st);
      if (done == world_) {
        const int code = WIFEXITED(st) ? WEXITSTATUS(st) : 1;
        if (WIFSIGNALED(st) || (code > 1 && code != scenario::kExitDeviation))
          spdlog::error("launch: binn-world ended with {}; stopping the robots", how_it_ended(st));
        world_ = -1;
        return code;
      }
      // A robot ends by itself (status 0) once the world has published its summary; any other
      // end before the run's end is a crash, and the run stops.
      if (!failed_robot_.empty()) return 1;
      if (g_interrupted) {
        spdlog::warn("launch: interrupted; stopping every process");
        return 130;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  /// The world ended the run: its robots end by themselves once they have its summary and have
  /// delivered their last state; they get 3 s before they are stopped.
  void let_robots_finish() {
    if (world_ >= 0 || g_interrupted) return;
    const auto grace = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (std::chrono::steady_clock::now() < grace && std::any_of(robots_.begin(), robots_.end(), [](pid_t p) { return p > 0; })) {
      int st = 0;
      if (reap(st) <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  /// Stops the world and the robots still running (the view, if any, stays for --view-linger);
  /// true when a child had to be killed or ended by a signal (its shared memory then lingers).
  bool stop_all() {
    std::vector<pid_t> all = robots_;
    all.push_back(world_);
    return tools::stop_all(all) || signalled_;
  }

  /// True once the world said on its pipe that the run has ended, or wrote this run's
  /// summary.json: a process that ends after that ended after the run's end (the world does
  /// both before it publishes the summary, on which the robots end; a full disk loses the file).
  bool run_has_ended() {
    char buf[16];
    while (!world_said_ended_ && end_pipe_ >= 0) {
      const ssize_t n = read(end_pipe_, buf, sizeof buf);
      if (n > 0) world_said_ended_ = true;
      if (n > 0 || (n < 0 && errno == EINTR)) continue;
      break;  // nothing yet (EAGAIN), or the world closed it without a word (0)
    }
    return world_said_ended_ || summary_written();
  }
  bool summary_written() const {
    std::error_code ec;
    return !summary_file_.empty() && std::filesystem::exists(summary_file_, ec) &&
           std::filesystem::last_write_time(summary_file_, ec) >= started_ && !ec;
  }

  /// The world's summary says it was stopped by a signal; the launcher, which sent it, adds
  /// why (`stopped_by`: interrupted, or which robot failed and how). False if that failed.
  bool record_why_stopped() const {
    if ((!g_interrupted && failed_robot_.empty()) || !summary_written()) return true;
    try {
      nlohmann::json j;
      std::ifstream(summary_file_) >> j;
      j["stopped_by"] = g_interrupted ? std::string("interrupted (binn launch got SIGINT or SIGTERM)")
                                      : "robot '" + failed_robot_ + "' failed before the run's end: " + failed_how_;
      service::write_file_atomically(summary_file_, j.dump(2) + "\n");
      return true;
    } catch (const std::exception& e) {
      spdlog::error("launch: could not record why the run stopped in {}: {}", summary_file_.string(), e.what());
      return false;
    }
  }

  const LaunchResult& result() const { return result_; }
  bool exited_after_end() const { return exited_after_end_; }
  pid_t view() const { return view_; }

 private:
  // A child that ended: noted (signalled?), and taken off the robots still running.
  pid_t reap(int& st) {
    const pid_t done = waitpid(-1, &st, WNOHANG);
    if (done <= 0) return done;
    if (done == view_) {  // the page is gone; the run goes on
      spdlog::warn("launch: binn view ended with {}; the run goes on without it", how_it_ended(st));
      view_ = -1;
      return done;
    }
    if (WIFSIGNALED(st)) signalled_ = true;
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      if (robots_[i] != done) continue;
      robots_[i] = -1;
      if (WIFEXITED(st) && WEXITSTATUS(st) == 0) break;
      if (world_ < 0 || run_has_ended()) {
        // An exit status of its own (not a signal: Fast DDS's teardown abort) says something of
        // the run is missing, e.g. a landscape snapshot that could not be written: exit 3.
        if (WIFEXITED(st)) exited_after_end_ = true;
        spdlog::warn("launch: robot '{}' ended with {} after the run's end; the run's verdict stands{}", robot_of_[i],
                     how_it_ended(st), WIFEXITED(st) ? " (its log says what failed; the exit code is 3)" : "");
        result_.failed_after_end.push_back(robot_of_[i]);
      } else if (respawns_[i] < a_.respawn && !g_interrupted) {
        // --respawn: the same command again; the robot rejoins from where the world holds its
        // body (binn-robot's hello, docs/robustness.md), and the run goes on.
        ++respawns_[i];
        spdlog::warn("launch: robot '{}' ended with {} before the run's end; respawning it ({} of at most {})", robot_of_[i],
                     how_it_ended(st), respawns_[i], a_.respawn);
        robots_[i] = spawn(robot_argv_[i], a_.log);
        result_.respawned.push_back(robot_of_[i]);
      } else if (failed_robot_.empty()) {
        failed_robot_ = robot_of_[i];
        failed_how_ = how_it_ended(st);
        spdlog::error("launch: robot '{}' failed ({}) before the run's end; stopping the run", robot_of_[i], failed_how_);
      }
      break;
    }
    return done;
  }

  const LaunchOptions& a_;
  const std::filesystem::path summary_file_;
  pid_t view_;
  const std::filesystem::file_time_type started_;
  std::vector<pid_t> robots_;
  std::vector<std::string> robot_of_;                 // robot_of_[i]: the id of robots_[i]
  std::vector<std::vector<std::string>> robot_argv_;  // per robot: its command line (a respawn runs it again)
  std::vector<int> respawns_;
  pid_t world_{-1};
  bool signalled_{false}, exited_after_end_{false};
  int end_pipe_{-1};                 // read end of the world's --end-fd pipe
  bool world_said_ended_{false};
  std::string failed_robot_, failed_how_;
  LaunchResult result_;
};

}  // namespace

LaunchResult launch_scenario(const LaunchOptions& opts) {
  const auto sc = scenario::load_scenario(opts.scenario);  // bad input: exit 2, nothing started
  const std::string world_exe = service_executable("BINN_WORLD_EXE", "binn-world");  // missing: exit 3, nothing started
  const std::string robot_exe = service_executable("BINN_ROBOT_EXE", "binn-robot");
  LaunchOptions a = opts;
  if (a.out.empty() && a.default_out) a.out = default_run_folder(sc.name);
  if (!a.out.empty() && !a.out_prepared) prepare_run_folder(a.out, a.force);  // a bad folder: exit 2, nothing started
  std::vector<std::string> common{"--domain", std::to_string(a.domain)};
  if (!a.profile.empty()) common.insert(common.end(), {"--profile", a.profile});
  std::optional<TempFolder> temp_security;
  setup_security(a, sc, temp_security, common);
  std::vector<std::string> w{world_exe, a.scenario};
  w.insert(w.end(), common.begin(), common.end());
  if (!a.out.empty()) w.insert(w.end(), {"--out", a.out});
  if (a.real_time > 0) w.insert(w.end(), {"--real-time", std::to_string(a.real_time)});
  // The world waits for the observers (and the recorder): they get every tick from tick 0.
  if (const int observers = a.observers + (a.record ? 1 : 0); observers > 0)
    w.insert(w.end(), {"--observers", std::to_string(observers)});
  // One run per domain (issue 16): the world looks for another world before its run and
  // refuses (exit 2) if one is there; the robots take only this run's world (its map carries
  // the run id), so a second run's robots never act in the first run.
  const std::string run_id = dds::run_id_text(dds::random_run_id());
  w.insert(w.end(), {"--exclusive-wait", std::to_string(a.exclusive_wait), "--run-id", run_id});
  std::printf("binn launch: %s: world + %zu robot(s) on domain %d%s%s\n", sc.name.c_str(), sc.robots.size(), a.domain,
              a.out.empty() ? "" : ", run folder ", a.out.c_str());
  std::fflush(stdout);
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const View started_view = start_view(a, common);
  Supervisor sup(a, summary_path(a), started_view.pid);
  for (const auto& r : sc.robots) {
    std::vector<std::string> argv{robot_exe, a.scenario, "--id", r.id};
    argv.insert(argv.end(), common.begin(), common.end());
    argv.insert(argv.end(), {"--run-id", run_id});
    if (a.robot_threads != 1) argv.insert(argv.end(), {"--threads", std::to_string(a.robot_threads)});
    if (!a.out.empty() && a.snapshot_every > 0)
      argv.insert(argv.end(), {"--snapshot-dir", a.out, "--snapshot-every", std::to_string(a.snapshot_every)});
    sup.start_robot(r.id, std::move(argv));
  }
  sup.start_world(w);
  int code = sup.supervise();
  sup.let_robots_finish();
  if (sup.stop_all()) clean_shared_memory();
  if (!sup.record_why_stopped() && held(code)) code = 3;
  LaunchResult result = sup.result();
  if (!a.out.empty() && a.pictures) draw_pictures(a.out, code);
  if (sup.exited_after_end() && held(code)) code = 3;
  if (!result.failed_after_end.empty())
    std::printf("binn launch: %zu robot process(es) failed after the run's end (see the log above); the verdict is the world's\n",
                result.failed_after_end.size());
  std::printf("binn launch: %s\n", code == 0                      ? "success"
                                   : code == scenario::kExitDeviation ? "success, with deviations from the thesis (the scenario's "
                                                                     "deviation: claims; summary.json: checks with status deviation)"
                                                                   : "FAILED");
  if (sup.view() > 0) finish_view(a, sup.view(), started_view.url, code);
  result.code = code;
  return result;
}

void add_launch_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<LaunchOptions>();
  args->default_out = true;
  CLI::App* cmd = app.add_subcommand(
      "launch",
      "Run a scenario: binn-world and one binn-robot per robot as separate processes over DDS, in lockstep "
      "(or in real time with --real-time).\n"
      "Exit codes: 0 the scenario succeeded (every check of its success criteria and expectations passed), 1 it did not\n"
      "(or a process failed), 4 every check held but some as deviations from the thesis (the scenario's deviation: claims),\n"
      "2 bad input, 3 a DDS or system failure (the message says which), 130 interrupted.");
  cmd->add_option("scenario", args->scenario, "scenario file (YAML), e.g. world/scenarios/swap.yaml")->required();
  cmd->add_option("--domain", args->domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  cmd->add_option("--exclusive-wait", args->exclusive_wait,
                  "binn-world --exclusive-wait: seconds the world looks for another world on the domain before its run (one "
                  "still there a lease later: it refuses, exit 2, and the launch stops); 0: do not look")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--profile", args->profile, binn::dds::kProfileOptionHelp);
  cmd->add_option("--out", args->out,
                  "run folder: scenario.yaml, summary.json (trajectories, collisions, why the run ended), trajectories.svg/.png, "
                  "landscape snapshots (landscape-ROBOT-TICK.csv/.png); it must be empty or new (default: runs/NAME-YYYYmmdd-HHMMSS)");
  cmd->add_flag("--force", args->force, "empty a non-empty --out folder first (its files are deleted)");
  cmd->add_option("--respawn", args->respawn,
                  "restart a robot that dies before the run's end, at most N times each (as ROS 2 launch's respawn); it rejoins "
                  "where the world holds its body and the run goes on; 0: a robot that dies stops the run")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--snapshot-every", args->snapshot_every,
                  "ticks between the robots' landscape snapshots in the run folder; 0: none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--robot-threads", args->robot_threads,
                  "threads of each robot's lattice step (binn-robot --threads); the robots share this host's cores")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--real-time", args->real_time,
                  "run in real time at FACTOR x the wall clock instead of lockstep (1 = the clock itself)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--view", args->view_port,
                  "start binn view on this port (0: any free one) before the run and print its URL: the run live in a browser "
                  "(docs/view.md)")
      ->check(CLI::Range(0, 65535))
      ->expected(0, 1)
      ->default_str("8765");
  cmd->add_option("--observers", args->observers,
                  "DDS tools beside the robots that read the clock, poses and moving obstacles (binn-world --observers): the "
                  "world starts tick 0 only once N of them have matched, so they miss no tick; --record adds its recorder")
      ->check(CLI::Range(0, 63))
      ->capture_default_str();
  cmd->add_flag("--record", args->record,
                "record every sample of every topic, with its arrival time, into the run folder's recording.jsonl: replay it "
                "with binn view RUN_DIR, print a topic with binn echo --from RUN_DIR TOPIC (docs/view.md)");
  cmd->add_flag("--secure", args->secure,
                "DDS Security with credentials made for this run (binn security init into RUN_DIR/security): only this run's "
                "world, robots and observer (the view, the recorder) join, every sample is encrypted, and each robot writes "
                "only its own topics (deploy/README.md, \"Secure runs\")");
  cmd->add_option("--security", args->security,
                  "DDS Security with the credentials in this folder (binn security init DIR --scenario FILE): the world, every "
                  "robot of the scenario and, with --view or --record, the observer must be in it");
  cmd->add_option("--view-linger", args->view_linger, "with --view: seconds the page stays after the run's end")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->callback([args, exit_code, cmd]() {
    if (cmd->count("--view") && args->view_port < 0) args->view_port = 8765;
    try {
      *exit_code = launch_scenario(*args).code;
    } catch (const scenario::ScenarioError& e) {
      spdlog::error("launch: {}", e.what());
      *exit_code = 2;
    } catch (const RunFolderError& e) {
      spdlog::error("launch: {}", e.what());
      *exit_code = 2;
    } catch (const MissingExecutableError& e) {
      spdlog::error("launch: {}", e.what());
      *exit_code = 3;
    } catch (const dds::SecurityError& e) {
      spdlog::error("launch: {}", e.what());
      *exit_code = 2;
    }
  });
}

}  // namespace binn::tools
