#pragma once
#include <CLI/CLI.hpp>

namespace binn::tools {

/// `binn launch SCENARIO [--domain N] [--profile FILE] [--out DIR]`: binn-world and one
/// binn-robot per robot as separate processes; exit code 0 only when the scenario succeeded.
void add_launch_command(CLI::App& app, int* exit_code);

}  // namespace binn::tools
