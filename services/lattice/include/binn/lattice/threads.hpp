#pragma once
/// How many threads a lattice step may use on this computer.

#include <cstdint>
#include <string>

namespace binn::lattice {

/// The cores this process may run on: its CPU affinity (taskset, cgroup cpusets), else the
/// hardware's count; at least 1.
int usable_cores();

/// `requested` threads capped at usable_cores(): more threads than cores only wait for each
/// other at every step's barrier (docs/performance.md). `warning` is set when capped.
struct ThreadChoice {
  int threads{1};
  std::string warning;  ///< empty: as requested
};
ThreadChoice cap_threads(int requested);

/// Picks, step by step, between one thread and the `threads` asked for, by the time each took
/// lately: threads share a step's work and meet at its barriers, so a thread that the OS has
/// taken off its core (another busy process) stalls the others for up to a time slice; then
/// one thread is faster (docs/performance.md "threads"). The faster choice runs, the other is
/// retried now and then: after kFirstProbe steps, twice as long after each retry that loses
/// (up to kLastProbe: a losing retry can cost a time slice), again after kFirstProbe once the
/// running choice has become twice as slow as when it was last compared (the other process
/// started or ended). A retry must be 10 % faster to switch. Which one runs does not change the
/// result: every neuron's arithmetic is the same for any thread count.
class ThreadChooser {
 public:
  static constexpr std::uint64_t kFirstProbe = 64, kLastProbe = 8192;
  explicit ThreadChooser(int threads = 1) : threads_(threads) {}
  int threads() const { return threads_; }
  /// The thread count for the next step.
  int next();
  /// The time the step that next() chose took.
  void took(double seconds);
  /// Steps run with one thread so far, and with `threads`.
  std::uint64_t steps_with_one() const { return runs_[0]; }
  std::uint64_t steps_with_all() const { return runs_[1]; }

 private:
  int threads_;
  std::uint64_t runs_[2]{0, 0};
  double mean_[2]{0, 0};  // exponentially weighted mean seconds per step: one thread, all
  int seen_[2]{0, 0};
  int last_{1};          // the choice of the step being timed (0: one thread, 1: all)
  bool probing_{false};  // that step retries the other choice
  int best_{1};
  std::uint64_t since_{0}, interval_{kFirstProbe};
  double compared_{0};  // the running choice's mean when it was last compared
};

}  // namespace binn::lattice
