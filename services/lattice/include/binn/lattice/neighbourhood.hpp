#pragma once
/// Isotropic neighbourhoods: the lateral connections of a neuron, eq. (2.5)-(2.6).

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

/// One connection offset of the neighbourhood.
struct Offset {
  Cell delta{};                 ///< coordinate offset (axes beyond the lattice's are 0)
  double distance{0.0};         ///< d of eq. (2.5), in metric units
  std::vector<Cell> between;    ///< cells (as offsets) that must be free for the move, unless corner cutting
};

/// The offsets of an isotropic neighbourhood, ordered by distance, then by
/// (θ, y, x) offset ascending. That order is the tie-break of the next-move rule.
class Neighbourhood {
 public:
  /// @throws ParameterError if the spec is invalid or a periodic axis is too short for r0.
  Neighbourhood(const Shape& shape, const NeighbourhoodSpec& spec);

  const std::vector<Offset>& offsets() const { return offsets_; }
  std::size_t size() const { return offsets_.size(); }
  const NeighbourhoodSpec& spec() const { return spec_; }
  /// Largest |offset| along each axis: the ghost padding a buffer needs.
  std::array<int, kMaxAxes> reach() const { return reach_; }
  /// Σ_j f(d_ij)/μ over the full neighbourhood, i.e. Σ 1/d (eq. 2.6 with μ = 1).
  double inverse_distance_sum() const { return inv_sum_; }

 private:
  NeighbourhoodSpec spec_;
  std::vector<Offset> offsets_;
  std::array<int, kMaxAxes> reach_{0, 0, 0};
  double inv_sum_{0.0};
};

/// c + d, wrapped on periodic axes (may lie outside non-periodic axes).
inline Cell shifted(const Shape& shape, const Cell& c, const Cell& d) {
  Cell j{};
  for (int a = 0; a < kMaxAxes; ++a) j[a] = c[a] + d[a];
  return shape.wrap(j);
}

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
