#pragma once
/// IDL ⇄ engine conversions, in one place: shapes, poses and lattice cells.

#include <cmath>
#include <optional>

#include "binn/dds/types.hpp"
#include "binn/lattice/cspace.hpp"
#include "binn/lattice/shape.hpp"

namespace binn::dds {

/// A wire shape as an engine obstacle. Returns nullopt (the caller logs and drops the sample)
/// for a non-finite coordinate, a negative radius or a polygon with fewer than 3 vertices.
std::optional<lattice::Obstacle> to_obstacle(const binn::msg::Shape2& s);
binn::msg::Shape2 to_wire(const lattice::Polygon& p);
binn::msg::Shape2 to_wire(const lattice::Circle& c);

/// The lattice cell nearest to a pose: x, y divided by the axes' cell sizes, θ to the nearest
/// heading bin (3-axis lattices). Returns nullopt outside the lattice or for non-finite values.
std::optional<lattice::Cell> to_cell(const lattice::Shape& shape, const binn::msg::Pose2D& p);
/// The pose of a lattice cell (its centre and bin heading).
binn::msg::Pose2D to_pose(const lattice::Shape& shape, const lattice::Cell& c);

}  // namespace binn::dds
