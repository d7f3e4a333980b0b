#pragma once
#include <CLI/CLI.hpp>

namespace binn::tools {
/// `binn mapf MAP.map FILE.scen --agents 8,16,32,64 [--rows FIRST] [--out DIR]`: MovingAI
/// multi-agent instances (the first k rows from FIRST are k agents) run through the real
/// service, world + one binn-robot per agent; a table (and mapf.json) of the results.
void add_mapf_command(CLI::App& app, int* exit_code);
}  // namespace binn::tools
