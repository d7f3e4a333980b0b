#pragma once
#include <string>
#include <vector>
#include <CLI/CLI.hpp>

namespace binn::tools {

/// What `binn launch` runs (also `binn mapf`, once per instance).
struct LaunchOptions {
  std::string scenario, profile, out;
  int domain{0};
  double real_time{0.0};    ///< > 0: binn-world --real-time FACTOR
  int snapshot_every{100};  ///< ticks between landscape snapshots in the run folder; 0: none
  int robot_threads{1};     ///< binn-robot --threads
  std::string log;          ///< non-empty: the processes' output goes to this file instead of the terminal
  bool pictures{true};      ///< draw the run folder's pictures at the end
};

/// How a launched run ended.
struct LaunchResult {
  int code{1};  ///< the world's exit code (0: the scenario succeeded); 1 also when a robot failed before the end; 130 interrupted
  /// Robots that ended with a failure or a signal after the run's end (only known with a run
  /// folder: after the world wrote summary.json). They do not change the verdict.
  std::vector<std::string> failed_after_end;
};

/// Starts binn-world and one binn-robot per robot, waits for the run's end and stops what is
/// left. A robot that fails before the run's end stops the run (code 1).
/// @throws world::ScenarioError for a bad scenario (nothing started).
LaunchResult launch_scenario(const LaunchOptions& a);

/// `binn launch SCENARIO [--domain N] [--profile FILE] [--out DIR]`: binn-world and one
/// binn-robot per robot as separate processes; exit code 0 only when the scenario succeeded.
void add_launch_command(CLI::App& app, int* exit_code);

}  // namespace binn::tools
