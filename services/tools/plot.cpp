#include "plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "movingai.hpp"  // InputError

namespace binn::tools {
namespace {

constexpr double kW = 800, kH = 520, kLeft = 80, kRight = 170, kTop = 50, kBottom = 60;

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

void draw(cairo_t* c, const PlotSpec& spec, const std::vector<Series>& series) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  if (!(x1 > x0)) x0 -= 1, x1 += 1;
  if (!(y1 > y0)) y0 -= 1, y1 += 1;
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  double sx = pw / (x1 - x0), sy = ph / (y1 - y0);
  if (spec.equal_aspect) sx = sy = std::min(sx, sy);
  auto X = [&](double v) { return kLeft + (v - x0) * sx; };
  auto Y = [&](double v) { return kTop + ph - (v - y0) * sy; };
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);
  cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(c, 0, 0, 0);
  cairo_set_font_size(c, 16);
  cairo_move_to(c, kLeft, 30);
  cairo_show_text(c, spec.title.c_str());
  // Frame, zero line, the axes' extreme values, labels.
  cairo_set_line_width(c, 1);
  cairo_rectangle(c, kLeft, kTop, pw, ph);
  cairo_stroke(c);
  if (y0 < 0 && y1 > 0) {
    cairo_set_source_rgb(c, 0.75, 0.75, 0.75);
    cairo_move_to(c, kLeft, Y(0));
    cairo_line_to(c, kLeft + pw, Y(0));
    cairo_stroke(c);
  }
  cairo_set_source_rgb(c, 0, 0, 0);
  cairo_set_font_size(c, 12);
  cairo_move_to(c, kLeft, kTop + ph + 18);
  cairo_show_text(c, fmt(x0).c_str());
  cairo_move_to(c, kLeft + pw - 30, kTop + ph + 18);
  cairo_show_text(c, fmt(x0 + pw / sx).c_str());
  cairo_move_to(c, 10, kTop + ph);
  cairo_show_text(c, fmt(y0).c_str());
  cairo_move_to(c, 10, kTop + 10);
  cairo_show_text(c, fmt(y0 + ph / sy).c_str());
  cairo_move_to(c, kLeft + pw / 2 - 30, kH - 20);
  cairo_show_text(c, spec.xlabel.c_str());
  cairo_move_to(c, 10, kTop - 8);
  cairo_show_text(c, spec.ylabel.c_str());
  // Series and legend.
  double ly = kTop + 10;
  for (const auto& s : series) {
    cairo_set_source_rgb(c, s.r, s.g, s.b);
    cairo_set_line_width(c, 1.6);
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(c, dash, s.dashed ? 2 : 0, 0);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (i == 0) cairo_move_to(c, X(s.x[i]), Y(s.y[i]));
      else cairo_line_to(c, X(s.x[i]), Y(s.y[i]));
    }
    cairo_stroke(c);
    cairo_move_to(c, kW - kRight + 15, ly);
    cairo_line_to(c, kW - kRight + 45, ly);
    cairo_stroke(c);
    cairo_set_dash(c, dash, 0, 0);
    cairo_set_source_rgb(c, 0, 0, 0);
    cairo_move_to(c, kW - kRight + 50, ly + 4);
    cairo_show_text(c, s.label.c_str());
    ly += 20;
  }
}

}  // namespace

void write_svg_png(const std::string& base, double w, double h, const std::function<void(cairo_t*)>& paint) {
  {
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> svg(
        cairo_svg_surface_create((base + ".svg").c_str(), w, h), &cairo_surface_destroy);
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(svg.get()), &cairo_destroy);
    paint(cr.get());
    cairo_surface_finish(svg.get());
    if (cairo_surface_status(svg.get()) != CAIRO_STATUS_SUCCESS) throw InputError(base + ".svg: cannot write SVG");
  }
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> png(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(w), static_cast<int>(h)), &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(png.get()), &cairo_destroy);
  paint(cr.get());
  if (cairo_surface_write_to_png(png.get(), (base + ".png").c_str()) != CAIRO_STATUS_SUCCESS)
    throw InputError(base + ".png: cannot write PNG");
}

void write_plot(const std::string& base, const PlotSpec& spec, const std::vector<Series>& series) {
  write_svg_png(base, kW, kH, [&](cairo_t* c) { draw(c, spec, series); });
}

}  // namespace binn::tools
