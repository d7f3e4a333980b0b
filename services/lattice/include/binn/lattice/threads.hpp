#pragma once
/// How many threads a lattice step may use on this computer.

#include <cstdint>
#include <string>

namespace binn::lattice {

/// How Network::step() chooses its threads (Network::ThreadPolicy, Network::set_threads).
enum class NetworkThreadPolicy { Adaptive, Timed, Fixed };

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

/// The busy time of a /proc/stat "cpu" line in clock ticks (user, nice, system, irq, softirq and
/// steal: the time the CPUs were not free for this process), or −1 when the line is not one.
std::int64_t parse_proc_stat_busy(const std::string& line);

/// Cores of this computer kept busy by other work over the last 50 ms or so: the CPUs' busy
/// time (/proc/stat, steal included) less this process's own CPU time, per wall second,
/// rounded down from .6 (a process busy half the time leaves its core to share). One estimate
/// for the whole process, refreshed by whichever caller finds it 50 ms old; −1 until the first
/// window has passed, and where the count does not describe this process's cores (no
/// /proc/stat, or a CPU affinity narrower than the online CPUs: the count is the machine's).
int busy_other_cores();

/// Picks, step by step, between one thread and the `threads` asked for, by the time each took
/// lately: threads share a step's work and meet at its barriers, so a thread that the OS has
/// taken off its core (another busy process) stalls the others for up to a time slice; then
/// one thread is faster (docs/performance.md "threads"). The faster choice runs, the other is
/// retried now and then, for kProbeSteps steps judged by the fastest (the first may wake the
/// other threads; one step over 3 × the running mean, a stalled thread, ends the retry at once):
/// after kFirstProbe steps, twice as long after each retry that loses
/// (up to kLastProbe: a losing retry can cost a time slice), again after kFirstProbe once the
/// running choice has become twice as slow as when it was last compared (the other process
/// started or ended). A retry must be 10 % faster to switch. Which one runs does not change the
/// result: every neuron's arithmetic is the same for any thread count.
///
/// The computer's load, where load() is fed (Network::ThreadPolicy::Adaptive, about every
/// millisecond, from busy_other_cores()): while the fewest busy cores among the last
/// kLoadSamples samples leave fewer than two cores free, next() runs one thread and retries
/// nothing — a retry would meet a stalled thread at the barrier, and cost a time slice for a
/// step of microseconds; with c cores free (c < threads) the multi-threaded choice uses c.
/// When cores come free again the many-thread choice is retried at once.
class ThreadChooser {
 public:
  static constexpr std::uint64_t kFirstProbe = 64, kLastProbe = 8192;
  static constexpr int kProbeSteps = 4;  ///< steps of one retry (judged by the fastest)
  static constexpr int kLoadSamples = 4;
  explicit ThreadChooser(int threads = 1) : threads_(threads), allowed_(threads) {}
  int threads() const { return threads_; }
  /// The thread count for the next step.
  int next();
  /// The time the step that next() chose took.
  void took(double seconds);
  /// A sample of the computer's load: `others` of its `cores` cores busy with other work
  /// (busy_other_cores(); a negative count is no sample).
  void load(int others, int cores);
  /// The most threads the load leaves room for (threads() with no sample yet).
  int allowed() const { return allowed_; }
  /// Steps the load kept to one thread (counted in steps_with_one() too).
  std::uint64_t steps_held() const { return held_; }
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
  int probe_left_{0};     // steps left in the retry under way
  double probe_min_{0};   // its fastest step so far
  std::uint64_t since_{0}, interval_{kFirstProbe};
  double compared_{0};  // the running choice's mean when it was last compared
  int allowed_;
  int samples_[kLoadSamples]{0, 0, 0, 0};
  int sampled_{0};
  bool held_last_{false};  // the step being timed was held to one thread by the load
  std::uint64_t held_{0};
};

}  // namespace binn::lattice
