#pragma once
#include <CLI/CLI.hpp>

namespace binn::tools {
/// `binn track`: the ch. 6 case study (NN + PD control of the two-link arm along an ellipse),
/// with figures in the manner of figs. 6.3–6.9.
void add_track_command(CLI::App& app, int* exit_code);
}  // namespace binn::tools
