#pragma once
/// Pictures of plans: a PNG of the grid, the path, start and goal.

#include <string>
#include <vector>

#include "binn/lattice/shape.hpp"
#include "movingai.hpp"

namespace binn::tools {

/// Writes `file` (PNG): obstacles dark, free cells light, optional activity shading
/// (log scale, one value per cell, dense order), the path in red, start green, goal blue;
/// above the map a strip (kPlanTitleStrip px) with `title` and a legend of those marks.
/// @throws InputError when the file cannot be written.
void write_plan_png(const std::string& file, const GridMap& map, const std::vector<lattice::Cell>& path,
                    const lattice::Cell& start, const lattice::Cell& goal,
                    const std::vector<double>& activity = {}, const std::string& title = "");
inline constexpr int kPlanTitleStrip = 44;

}  // namespace binn::tools
