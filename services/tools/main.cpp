// binn — the user CLI. Subcommands are registered by their own files.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <exception>

#include "binn/lattice/error.hpp"
#include "binn/lattice/isa.hpp"

#include "echo_command.hpp"
#include "launch_command.hpp"
#include "mapf_command.hpp"
#include "plan_command.hpp"
#include "run_pictures.hpp"
#include "security_command.hpp"
#include "track_command.hpp"
#include "view_command.hpp"

int main(int argc, char** argv) {
  // Messages on stderr: stdout carries the data (`binn echo` JSON lines, `--json` results).
  spdlog::set_default_logger(spdlog::stderr_color_mt("binn"));
  spdlog::set_pattern("binn: %^%l%$: %v");
  CLI::App app{"binn — distributed multi-robot motion planning with Yang–Meng neural lattices"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] { return binn::lattice::version_report("binn"); });
  try {
    binn::lattice::isa_in_use();  // a bad BINN_ISA is refused before anything starts
  } catch (const binn::lattice::ParameterError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  int code = 0;
  binn::tools::add_plan_command(app, &code);
  binn::tools::add_echo_command(app, &code);
  binn::tools::add_launch_command(app, &code);
  binn::tools::add_mapf_command(app, &code);
  binn::tools::add_track_command(app, &code);
  binn::tools::add_render_command(app, &code);
  binn::tools::add_view_command(app, &code);
  binn::tools::add_security_command(app, &code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // usage error
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 3;
  }
  return code;
}
