#pragma once
/// `binn view`: a read-only web page of a running system, live over DDS (docs/view.md).
#include <CLI/CLI.hpp>

#include <string>

namespace binn::tools {

/// `binn view --domain N [--port P] [--bind ADDR] [--duration S]`.
void add_view_command(CLI::App& app, int* exit_code);

/// The page binn view serves (plain HTML, canvas and JavaScript: nothing from a network).
const std::string& view_page();

}  // namespace binn::tools
