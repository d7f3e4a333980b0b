#include "binn/lattice/threads.hpp"

#include <algorithm>
#include <thread>

#if defined(__linux__)
#include <sched.h>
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

int ThreadChooser::next() {
  if (threads_ <= 1) return 1;
  probing_ = false;
  if (seen_[0] < 2 || seen_[1] < 2) {  // two steps of each first, alternately
    last_ = seen_[1] <= seen_[0] ? 1 : 0;
  } else if (++since_ >= interval_) {
    last_ = 1 - best_;
    probing_ = true;
    since_ = 0;
  } else {
    last_ = best_;
  }
  return last_ ? threads_ : 1;
}

void ThreadChooser::took(double seconds) {
  if (threads_ <= 1) return;
  const int i = last_;
  ++runs_[i];
  mean_[i] = seen_[i] ? 0.75 * mean_[i] + 0.25 * seconds : seconds;
  ++seen_[i];
  if (seen_[0] < 2 || seen_[1] < 2) return;
  if (seen_[0] == 2 && seen_[1] == 2 && !probing_) {  // seeded: the faster one runs
    best_ = mean_[1] <= mean_[0] ? 1 : 0;
    compared_ = mean_[best_];
    return;
  }
  if (probing_) {
    if (seconds < 0.9 * mean_[best_]) {  // the other choice is faster now
      best_ = i;
      mean_[i] = seconds;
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
