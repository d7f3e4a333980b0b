#pragma once
/// `binn security init DIR`, `binn security check DIR IDENTITY`: DDS Security credentials
/// (deploy/README.md, "Secure runs"; binn/dds/security.hpp).
#include <CLI/CLI.hpp>

namespace binn::tools {

void add_security_command(CLI::App& app, int* exit_code);

}  // namespace binn::tools
