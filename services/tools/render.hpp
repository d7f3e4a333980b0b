#pragma once
/// Pictures of plans: a PNG of the grid, the path, start and goal.

#include <string>
#include <vector>

#include "binn/lattice/shape.hpp"
#include "movingai.hpp"

namespace binn::tools {

/// A robot with a footprint and a heading (binn plan --robot holonomic/car): its rectangle in
/// the robot frame (cells, base point at 0,0, heading +x) and the heading bins of axis 2.
struct PlanBody {
  double x0{0}, y0{0}, x1{0}, y1{0};
  int headings{0};
};

/// What write_plan_png() drew.
struct PlanPicture {
  int footprints{0};  ///< footprints drawn along the path (with a body), start and goal included
  double px{0};       ///< pixels per cell; cell (x, y)'s centre is at ((x + 0.5)·px, kPlanTitleStrip + (y + 0.5)·px)
};

/// Writes `file` (PNG): obstacles dark, free cells light, optional activity shading
/// (log scale, one value per cell, dense order), the path in red, start green, goal blue;
/// with a body, its footprint and heading (an arrow from the base point) at the start, the
/// goal and at most 12 poses evenly along the path; above the map a strip (kPlanTitleStrip px)
/// with `title` and a legend of those marks.
/// @throws InputError when the file cannot be written.
PlanPicture write_plan_png(const std::string& file, const GridMap& map, const std::vector<lattice::Cell>& path,
                           const lattice::Cell& start, const lattice::Cell& goal,
                           const std::vector<double>& activity = {}, const std::string& title = "",
                           const PlanBody* body = nullptr);
inline constexpr int kPlanTitleStrip = 44;

}  // namespace binn::tools
