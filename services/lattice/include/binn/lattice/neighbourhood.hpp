#pragma once
/// Neighbourhoods: the lateral connections of a neuron. Isotropic, eq. (2.5)-(2.6), or the
/// nonholonomic car's six motion primitives per heading bin, eq. (5.4)-(5.7).

#include <array>
#include <vector>

#include "binn/lattice/shape.hpp"

namespace binn::lattice {

/// How the receptive field is built.
struct NeighbourhoodSpec {
  /// Receptive-field radius r0 of eq. (2.6), in metric units; offsets with 0 < d < r0 connect.
  double r0{2.0};
  /// Per-axis metric: the length of one cell step along each axis when measuring d.
  /// The thesis measures every axis in cells: {1, 1, 1}.
  std::array<double, kMaxAxes> metric{1.0, 1.0, 1.0};
  /// false (default, the MovingAI convention): a diagonal move, and the lateral connection
  /// along it, needs every cell between the two ends free (both side cells in 2-D).
  bool corner_cutting{false};

  /// @throws ParameterError naming the field and its allowed range.
  void validate() const;
};

/// The car of thesis ch. 5 on an x, y, θ lattice (θ periodic, n bins): per heading bin the six
/// primitives {−v0, v0} × {−Kmax, 0, Kmax} of eq. (5.4), integrated over one step, eq. (5.5),
/// and snapped to lattice cells (docs/cspace.md).
struct CarSpec {
  /// Minimum turning radius R = 1/Kmax in cells. A turning step changes the heading by exactly
  /// one bin, so its arc length is v0 = R·2π/n; a straight step has the same length. The
  /// default, 7.6 with 24 bins, makes a step 1.99 cells: primitives land within half a cell of
  /// their ideal end points (docs/cspace.md).
  double turning_radius{7.6};
  /// Length of one heading bin when measuring the connection distance d (eq. 5.7).
  double heading_metric{1.0};

  /// @throws ParameterError naming the field and its allowed range.
  void validate() const;
};

/// One connection offset of the neighbourhood.
struct Offset {
  Cell delta{};                 ///< coordinate offset (axes beyond the lattice's are 0)
  double distance{0.0};         ///< d of eq. (2.5), in metric units
  std::vector<Cell> between;    ///< cells (as offsets) that must be free for the move, unless corner cutting
  // Car primitives only: the motion this offset stands for.
  int direction{0};             ///< +1 forward, −1 backward, 0 not a car primitive
  double curvature{0.0};        ///< signed K of the primitive (1/cells)
};

/// The offsets of a neighbourhood. Isotropic: one list for every cell, ordered by distance,
/// then by (θ, y, x) offset ascending. Car: one list of six per heading bin (axis 2), in the
/// order forward straight, left, right, backward straight, left, right. That order is the
/// tie-break of the next-move rule.
class Neighbourhood {
 public:
  /// @throws ParameterError if the spec is invalid or a periodic axis is too short for r0.
  Neighbourhood(const Shape& shape, const NeighbourhoodSpec& spec);
  /// The car's primitives. @throws ParameterError for a lattice without a periodic axis 2 or
  /// a turning radius whose straight step rounds to no move.
  static Neighbourhood car(const Shape& shape, const CarSpec& spec);

  /// The offsets of cells in heading plane `plane` (every plane's for isotropic ones).
  const std::vector<Offset>& offsets(int plane = 0) const { return planes_.empty() ? offsets_ : planes_[plane]; }
  /// Number of offset lists: 1 (isotropic) or the heading bins (car).
  int planes() const { return planes_.empty() ? 1 : static_cast<int>(planes_.size()); }
  bool is_car() const { return !planes_.empty(); }
  const CarSpec& car_spec() const { return car_; }
  std::size_t size() const { return offsets(0).size(); }
  const NeighbourhoodSpec& spec() const { return spec_; }
  /// Largest |offset| along each axis: the ghost padding a buffer needs.
  std::array<int, kMaxAxes> reach() const { return reach_; }
  /// Σ_j f(d_ij)/μ over the full neighbourhood, i.e. Σ 1/d (eq. 2.6 with μ = 1); the
  /// largest over the planes for a car.
  double inverse_distance_sum() const { return inv_sum_; }

 private:
  Neighbourhood() = default;
  NeighbourhoodSpec spec_;
  CarSpec car_;
  std::vector<Offset> offsets_;
  std::vector<std::vector<Offset>> planes_;
  std::array<int, kMaxAxes> reach_{0, 0, 0};
  double inv_sum_{0.0};
};

/// c + d, wrapped on periodic axes (may lie outside non-periodic axes).
inline Cell shifted(const Shape& shape, const Cell& c, const Cell& d) {
  Cell j{};
  for (int a = 0; a < kMaxAxes; ++a) j[a] = c[a] + d[a];
  return shape.wrap(j);
}

/// The offset of `nb` that takes cell `from` to `to` (wrapped on periodic axes), or nullptr:
/// whether a move is one of the lattice's connections — for a car, one of the six motion
/// primitives of `from`'s heading bin, eq. (5.4)–(5.5). Robots check their commands with it and
/// the world checks what it is commanded (a planner that breaks the rule is caught twice).
const Offset* connecting_offset(const Shape& shape, const Neighbourhood& nb, const Cell& from, const Cell& to);

/// The move (or connection) from c along o is clear: every cell between the two ends is
/// inside the lattice and not blocked, unless corner cutting. The destination itself is
/// not checked. `blocked(cell)` answers for cells inside the lattice.
template <class IsBlocked>
bool between_clear(const Shape& shape, const Cell& c, const Offset& o, bool corner_cutting,
                   IsBlocked&& blocked) {
  if (corner_cutting) return true;
  for (const auto& b : o.between) {
    const Cell m = shifted(shape, c, b);
    if (!shape.contains(m) || blocked(m)) return false;
  }
  return true;
}

}  // namespace binn::lattice
