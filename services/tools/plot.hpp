#pragma once
/// Line plots for the CLI's figures, written as SVG and PNG (cairo).
#include <functional>
#include <string>
#include <vector>

typedef struct _cairo cairo_t;  // <cairo.h>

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

/// Draws a w × h picture twice, into BASE.svg and BASE.png. @throws InputError if a file
/// cannot be written.
void write_svg_png(const std::string& base, double w, double h, const std::function<void(cairo_t*)>& draw);

/// Writes BASE.svg and BASE.png. @throws InputError if a file cannot be written.
void write_plot(const std::string& base, const PlotSpec& spec, const std::vector<Series>& series);

}  // namespace binn::tools
