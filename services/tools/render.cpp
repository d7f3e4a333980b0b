#include "render.hpp"

#include "binn/lattice/cspace.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace binn::tools {

PlanPicture write_plan_png(const std::string& file, const GridMap& map, const std::vector<lattice::Cell>& path,
                           const lattice::Cell& start, const lattice::Cell& goal, const std::vector<double>& activity,
                           const std::string& title, const PlanBody* body) {
  PlanPicture out;
  const double px = std::clamp(1024.0 / std::max(map.width, map.height), 2.0, 24.0);
  const int W = std::max(360, static_cast<int>(std::ceil(map.width * px)));
  const int H = static_cast<int>(std::ceil(map.height * px)) + kPlanTitleStrip;
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H), &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), &cairo_destroy);
  cairo_t* c = cr.get();
  // The strip: the title, then the legend of the marks below.
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);
  cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(c, 0, 0, 0);
  cairo_set_font_size(c, 13);
  cairo_move_to(c, 6, 17);
  cairo_show_text(c, title.c_str());
  cairo_set_font_size(c, 11);
  double lx = 6;
  auto key = [&](double r, double g, double b, bool line, const char* what) {
    cairo_set_source_rgb(c, r, g, b);
    if (line) {
      cairo_set_line_width(c, 3);
      cairo_move_to(c, lx, 34);
      cairo_line_to(c, lx + 14, 34);
      cairo_stroke(c);
    } else {
      cairo_arc(c, lx + 6, 34, 5, 0, 2 * M_PI);
      cairo_fill(c);
    }
    cairo_set_source_rgb(c, 0, 0, 0);
    cairo_move_to(c, lx + 18, 38);
    cairo_show_text(c, what);
    cairo_text_extents_t e;
    cairo_text_extents(c, what, &e);
    lx += 18 + e.x_advance + 14;
  };
  key(0.1, 0.65, 0.2, false, "start");
  key(0.1, 0.3, 0.9, false, "goal");
  key(0.85, 0.1, 0.1, true, "path");
  if (body) key(0.55, 0.2, 0.75, true, "footprint, heading");
  key(0.15, 0.15, 0.18, false, activity.empty() ? "obstacles" : "obstacles (blue: activity, log scale)");
  cairo_translate(c, 0, kPlanTitleStrip);
  // Activity on a log scale between the smallest positive value and B: the landscape's shape.
  double lo = 0.0, hi = 0.0;
  if (!activity.empty()) {
    double mn = 1e300, mx = 0.0;
    for (double v : activity)
      if (v > 0.0) { mn = std::min(mn, v); mx = std::max(mx, v); }
    if (mx > 0.0) { lo = std::log(mn); hi = std::log(mx); }
  }
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * map.width + x;
      if (map.blocked[i]) {
        cairo_set_source_rgb(c, 0.15, 0.15, 0.18);
      } else if (hi > lo && activity[i] > 0.0) {
        const double t = (std::log(activity[i]) - lo) / (hi - lo);
        cairo_set_source_rgb(c, 0.95 - 0.25 * t, 0.95 - 0.1 * t, 0.95);
      } else {
        cairo_set_source_rgb(c, 0.96, 0.96, 0.94);
      }
      cairo_rectangle(c, x * px, y * px, px, px);
      cairo_fill(c);
    }
  if (!path.empty()) {
    cairo_set_source_rgb(c, 0.85, 0.1, 0.1);
    cairo_set_line_width(c, std::max(1.5, px * 0.35));
    cairo_set_line_join(c, CAIRO_LINE_JOIN_ROUND);
    cairo_move_to(c, (path[0][0] + 0.5) * px, (path[0][1] + 0.5) * px);
    for (const auto& p : path) cairo_line_to(c, (p[0] + 0.5) * px, (p[1] + 0.5) * px);
    cairo_stroke(c);
  }
  // The body at a pose (x, y, heading bin k) in lattice coordinates (the map's x right, y down).
  auto footprint = [&](const lattice::Cell& p, double alpha) {
    const double th = 2 * M_PI * p[2] / body->headings;
    const lattice::Polygon fp =
        lattice::placed(lattice::rectangle(body->x0, body->y0, body->x1, body->y1), p[0], p[1], th);
    auto X = [&](double x) { return (x + 0.5) * px; };
    cairo_move_to(c, X(fp.v[0].x), X(fp.v[0].y));
    for (const auto& v : fp.v) cairo_line_to(c, X(v.x), X(v.y));
    cairo_close_path(c);
    cairo_set_source_rgba(c, 0.55, 0.2, 0.75, alpha);
    cairo_fill_preserve(c);
    cairo_set_source_rgb(c, 0.55, 0.2, 0.75);
    cairo_set_line_width(c, std::max(1.0, px * 0.08));
    cairo_stroke(c);
    const double len = std::max(0.6, 0.8 * (body->x1 - std::max(0.0, body->x0)));  // the arrow: base point forward
    const double ex = p[0] + len * std::cos(th), ey = p[1] + len * std::sin(th);
    cairo_set_line_width(c, std::max(1.5, px * 0.15));
    cairo_move_to(c, X(p[0]), X(p[1]));
    cairo_line_to(c, X(ex), X(ey));
    cairo_stroke(c);
    const double h = std::max(0.25, 0.3 * len);
    for (const double side : {-1.0, 1.0}) {
      cairo_move_to(c, X(ex), X(ey));
      cairo_line_to(c, X(ex - h * std::cos(th + side * 0.5)), X(ey - h * std::sin(th + side * 0.5)));
      cairo_stroke(c);
    }
    ++out.footprints;
  };
  out.px = px;
  auto dot = [&](const lattice::Cell& p, double r, double g, double b) {
    cairo_set_source_rgb(c, r, g, b);
    cairo_arc(c, (p[0] + 0.5) * px, (p[1] + 0.5) * px, std::max(3.0, px * 0.8), 0, 2 * M_PI);
    cairo_fill(c);
  };
  dot(start, 0.1, 0.65, 0.2);
  dot(goal, 0.1, 0.3, 0.9);
  if (body && body->headings > 0) {  // above the start and goal dots: their headings show
    std::vector<lattice::Cell> poses{start};
    const std::size_t n = path.size();
    if (n > 2) {
      const std::size_t every = std::max<std::size_t>(1, (n - 1 + 12) / 13);  // at most 12 between start and goal
      for (std::size_t i = every; i + 1 < n; i += every) poses.push_back(path[i]);
    }
    poses.push_back(goal);
    for (const auto& p : poses) footprint(p, 0.18);
  }
  if (cairo_surface_write_to_png(surface.get(), file.c_str()) != CAIRO_STATUS_SUCCESS)
    throw InputError(file + ": cannot write PNG");
  return out;
}

}  // namespace binn::tools
