#pragma once
/// Configuration-space rasterisation (thesis ch. 4, fig. 4.1): workspace obstacles → the
/// configurations (x, y, θ) at which a robot's polygonal footprint would overlap them.
///
/// Coordinates: workspace units (metres, or the thesis' blocks). Lattice cell (i, j, k) is the
/// pose with base point (i·cx, j·cy) (cx, cy the cell sizes of axes 0 and 1) and heading
/// θ_k = k·2π/n (n = size of axis 2, periodic; a 2-axis lattice is a point robot, θ = 0).
/// The footprint is given in the robot frame: base point at the origin, heading along +x.
///
/// Conservative: a configuration is free only if the footprint at that pose, grown by
/// `margin`, does not touch any obstacle (touching counts as overlap). The default margin is 0:
/// exact at the lattice poses. To cover the motion between neighbouring poses, use
/// sweep_margin(): half a cell diagonal plus the arc the footprint's farthest point travels in
/// half a heading bin (docs/cspace.md).

#include <cstdint>
#include <span>
#include <variant>
#include <vector>

#include "binn/lattice/shape.hpp"

namespace binn::lattice {

struct Vec2 {
  double x{0}, y{0};
};

/// A convex polygon (either orientation; stored counter-clockwise).
struct Polygon {
  std::vector<Vec2> v;
};

struct Circle {
  Vec2 c;
  double r{0};
};

/// An axis-aligned rectangle [x0, x1] × [y0, y1] as a polygon.
Polygon rectangle(double x0, double y0, double x1, double y1);
/// The square of lattice cell (i, j): centred on (i·cx, j·cy), cx × cy.
Polygon cell_square(int i, int j, double cx = 1.0, double cy = 1.0);
/// A polygon placed at a pose: rotated by theta about the origin, then translated by (x, y).
Polygon placed(const Polygon& p, double x, double y, double theta);
/// Distance from p to the segment a–b.
double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b);
/// Whether q lies inside the convex counter-clockwise polygon p or on its boundary (a point
/// up to `tolerance` outside an edge's line counts as on it); false for fewer than 3 vertices.
bool contains(const Polygon& p, const Vec2& q, double tolerance = 0.0);
/// Convex hull of points (counter-clockwise, no collinear points).
Polygon convex_hull(std::vector<Vec2> pts);
/// Minkowski sum of two convex counter-clockwise polygons with at least 3 vertices and none
/// collinear (as convex_hull() returns them), by merging their edges: O(n + m).
Polygon minkowski_sum(const Polygon& a, const Polygon& b);

using Obstacle = std::variant<Polygon, Circle>;

class CSpace {
 public:
  /// @throws ParameterError if the footprint is empty or the lattice has no heading axis but
  /// the footprint is not a point (2-axis lattices take any footprint at heading 0).
  CSpace(const Shape& lattice, Polygon footprint, double margin = 0.0);

  /// The margin that makes the free set conservative for motion between neighbouring poses.
  static double sweep_margin(const Shape& lattice, const Polygon& footprint);

  /// Adds an obstacle; returns its id.
  int add(const Obstacle& o);
  /// Replaces an obstacle's geometry (a moving obstacle or a peer's footprint at its new
  /// pose): only the configurations it leaves or enters change.
  void move(int id, const Obstacle& o);
  void remove(int id);

  /// Dense occupancy of the lattice (Indexer order, pad 0): 1 = forbidden configuration.
  std::span<const std::uint8_t> blocked() const { return blocked_; }
  bool blocked(const Cell& c) const { return blocked_[ix_.index(c)] != 0; }
  /// Dense indices whose forbidden flag changed since the last call (each once).
  std::vector<std::int64_t> take_changes();

  const Shape& shape() const { return shape_; }
  int headings() const { return headings_; }
  double heading(int k) const;

 private:
  void cover(const Obstacle& o, std::vector<std::int64_t>& out) const;
  void apply(const std::vector<std::int64_t>& cells, int delta);

  Shape shape_;
  Indexer ix_;
  Polygon footprint_;
  double margin_{0};
  int headings_{1};
  std::vector<Polygon> reflected_;        // −footprint rotated to each heading bin
  std::vector<std::uint16_t> count_;      // obstacles covering each configuration
  std::vector<std::uint8_t> blocked_, reported_;
  std::vector<std::int64_t> flipped_;
  std::vector<std::vector<std::int64_t>> covers_;  // per obstacle id
  std::vector<bool> live_;
};

}  // namespace binn::lattice
