#pragma once
/// Line plots for the CLI's figures, written as SVG and PNG (cairo).
#include <string>
#include <vector>

namespace binn::tools {

struct Series {
  std::string label;
  double r, g, b;  ///< colour
  std::vector<double> x, y;
  bool dashed{false};
};

struct PlotSpec {
  std::string title, xlabel, ylabel;
  bool equal_aspect{false};  ///< same scale on both axes (workspace paths)
};

/// Writes BASE.svg and BASE.png. @throws InputError if a file cannot be written.
void write_plot(const std::string& base, const PlotSpec& spec, const std::vector<Series>& series);

}  // namespace binn::tools
