#pragma once
#include <string>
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

/// Starts binn-world and one binn-robot per robot, waits for the run's end and stops what is
/// left. @returns the world's exit code (0: the scenario succeeded), 130 when interrupted.
/// @throws world::ScenarioError for a bad scenario (nothing started).
int launch_scenario(const LaunchOptions& a);

/// `binn launch SCENARIO [--domain N] [--profile FILE] [--out DIR]`: binn-world and one
/// binn-robot per robot as separate processes; exit code 0 only when the scenario succeeded.
void add_launch_command(CLI::App& app, int* exit_code);

}  // namespace binn::tools
