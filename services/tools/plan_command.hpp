#pragma once
/// `binn plan`: the engine as a user tool (offline planning on MovingAI maps).

#include <CLI/CLI.hpp>

#include <memory>

namespace binn::tools {

/// Registers `plan` on the app. The returned callback result is stored in *exit_code.
void add_plan_command(CLI::App& app, int* exit_code);

}  // namespace binn::tools
