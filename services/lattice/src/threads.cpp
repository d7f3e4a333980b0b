#include "binn/lattice/threads.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#if defined(__linux__)
#include <sched.h>
#include <time.h>
#include <unistd.h>
#endif

namespace binn::lattice {

int usable_cores() {
#if defined(__linux__)
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

ThreadChoice cap_threads(int requested) {
  const int cores = usable_cores();
  ThreadChoice c{std::max(1, requested), {}};
  if (c.threads > cores) {
    c.warning = "--threads " + std::to_string(c.threads) + " is more than the " + std::to_string(cores) +
                " core" + (cores == 1 ? "" : "s") + " this process may run on: using " + std::to_string(cores);
    c.threads = cores;
  }
  return c;
}

std::int64_t parse_proc_stat_busy(const std::string& line) {
  std::istringstream in(line);
  std::string name;
  if (!(in >> name) || name != "cpu") return -1;
  std::int64_t f[8];  // user nice system idle iowait irq softirq steal
  for (auto& v : f) {
    if (!(in >> v) || v < 0) return -1;
  }
  return f[0] + f[1] + f[2] + f[5] + f[6] + f[7];
}

#if defined(__linux__)
namespace {

// The process-wide estimate behind busy_other_cores().
struct LoadMonitor {
  static constexpr double kWindow = 0.05;  // seconds
  std::mutex mutex;  // guards what follows `due`
  std::atomic<int> estimate{-1};
  std::atomic<double> due{0};  // the monotonic time from which the estimate is old
  bool started{false};
  double wall{0}, busy{0}, own{0};  // at the window's start, seconds
  double tick{0};
  bool usable{true};

  static double seconds(clockid_t clock) {
    timespec ts{};
    clock_gettime(clock, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  double busy_now() const {  // −1: unreadable
    std::FILE* f = std::fopen("/proc/stat", "re");
    if (f == nullptr) return -1;
    char buf[256];
    const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    const std::string text(buf, n);
    const auto ticks = parse_proc_stat_busy(text.substr(0, text.find('\n')));
    return ticks < 0 ? -1 : static_cast<double>(ticks) * tick;
  }
  int get() {
    const double now = seconds(CLOCK_MONOTONIC);
    if (now < due.load(std::memory_order_relaxed)) return estimate.load(std::memory_order_relaxed);
    std::unique_lock lock(mutex, std::try_to_lock);
    if (!lock.owns_lock()) return estimate.load(std::memory_order_relaxed);  // another caller refreshes it
    if (!usable) return -1;
    if (!started) {
      const long hz = sysconf(_SC_CLK_TCK);
      usable = hz > 0 && sysconf(_SC_NPROCESSORS_ONLN) == usable_cores();
      tick = usable ? 1.0 / static_cast<double>(hz) : 0;
    }
    const double b = usable ? busy_now() : -1;
    if (b < 0) {
      usable = false;
      estimate.store(-1, std::memory_order_relaxed);
      due.store(std::numeric_limits<double>::infinity(), std::memory_order_relaxed);  // never again
      return -1;
    }
    const double o = seconds(CLOCK_PROCESS_CPUTIME_ID);
    if (started && now > wall) {
      const double cores = std::max(0.0, (b - busy) - (o - own)) / (now - wall);
      estimate.store(static_cast<int>(std::floor(cores + 0.4)), std::memory_order_relaxed);
    }
    started = true;
    wall = now;
    busy = b;
    own = o;
    due.store(now + kWindow, std::memory_order_relaxed);
    return estimate.load(std::memory_order_relaxed);
  }
};

}  // namespace
#endif

int busy_other_cores() {
#if defined(__linux__)
  static LoadMonitor monitor;
  return monitor.get();
#else
  return -1;
#endif
}

void ThreadChooser::load(int others, int cores) {
  if (threads_ <= 1 || others < 0) return;
  samples_[sampled_++ % kLoadSamples] = others;
  const int n = std::min(sampled_, kLoadSamples);
  const int fewest = *std::min_element(samples_, samples_ + n);
  const int was = allowed_;
  allowed_ = std::clamp(cores - fewest, 1, threads_);
  if (was <= 1 && allowed_ > 1 && seen_[0] >= 2 && seen_[1] >= 2 && best_ == 0) {
    since_ = interval_ = kFirstProbe;  // cores came free: retry the threads at the next step
  }
}

int ThreadChooser::next() {
  if (threads_ <= 1) return 1;
  probing_ = false;
  held_last_ = allowed_ <= 1;
  if (held_last_) {  // no core free for a second thread: one, and no retry
    last_ = 0;
    return 1;
  }
  if (seen_[0] < 2 || seen_[1] < 2) {  // two steps of each first, alternately
    last_ = seen_[1] <= seen_[0] ? 1 : 0;
  } else if (probe_left_ > 0) {  // the retry goes on
    last_ = 1 - best_;
    probing_ = true;
  } else if (++since_ >= interval_) {
    last_ = 1 - best_;
    probing_ = true;
    probe_left_ = kProbeSteps;
    probe_min_ = std::numeric_limits<double>::infinity();
    since_ = 0;
  } else {
    last_ = best_;
  }
  return last_ ? allowed_ : 1;
}

void ThreadChooser::took(double seconds) {
  if (threads_ <= 1) return;
  const int i = last_;
  ++runs_[i];
  if (held_last_) {  // held by the load: one thread's mean follows, nothing is compared
    ++held_;
    mean_[0] = seen_[0] ? 0.75 * mean_[0] + 0.25 * seconds : seconds;
    return;
  }
  // Seeding (the first two steps of each): the faster of the two, as a retry is judged — the
  // threads' first step starts their team and faults their scratch in (on 200×200×72 it once
  // weighed three quarters of the seed, and a network ran one thread for its first 64 steps).
  if (seen_[i] < 2) mean_[i] = seen_[i] ? std::min(mean_[i], seconds) : seconds;
  else mean_[i] = 0.75 * mean_[i] + 0.25 * seconds;
  ++seen_[i];
  if (seen_[0] < 2 || seen_[1] < 2) return;
  if (seen_[0] == 2 && seen_[1] == 2 && !probing_) {  // seeded: the faster one runs
    best_ = mean_[1] <= mean_[0] ? 1 : 0;
    compared_ = mean_[best_];
    return;
  }
  if (probing_) {
    // A retry runs kProbeSteps steps and is judged by its fastest: its first step may wake the
    // other threads (tens of microseconds). One far slower step (a stalled thread: a time
    // slice) ends it at once.
    probe_min_ = std::min(probe_min_, seconds);
    probe_left_ = seconds > 3 * mean_[best_] ? 0 : probe_left_ - 1;
    if (probe_left_ > 0) return;
    if (probe_min_ < 0.9 * mean_[best_]) {  // the other choice is faster now
      best_ = i;
      mean_[i] = probe_min_;
      interval_ = kFirstProbe;
    } else {
      interval_ = std::min(2 * interval_, kLastProbe);
    }
    compared_ = mean_[best_];
  } else if (mean_[i] > 2 * compared_) {  // the running choice got slower: compare again soon
    interval_ = kFirstProbe;
    since_ = std::min(since_, kFirstProbe);
    compared_ = mean_[i];
  }
}

}  // namespace binn::lattice
