#pragma once
#include <CLI/CLI.hpp>

namespace binn::tools {

/// `binn echo TOPIC [--count N] [--domain D] [--timeout S]`, `binn echo --list`.
void add_echo_command(CLI::App& app, int* exit_code);

}  // namespace binn::tools
