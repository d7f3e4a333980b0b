#pragma once
/// Dijkstra over the same move graph as the network: the baseline binn's paths are
/// compared with in tests and benchmarks (not used for planning).

#include <cstdint>
#include <span>
#include <vector>

#include "binn/lattice/neighbourhood.hpp"

namespace binn::lattice {

struct ShortestPath {
  bool found{false};
  double length{0.0};        ///< Σ metric distance of the moves
  std::vector<Cell> path;    ///< start … goal, empty when not found
};

/// Shortest path from start to goal over the legal moves of `Neighbourhood(shape, spec)`;
/// edge cost = the offset's metric distance. `blocked` is dense (Indexer order), non-zero = blocked.
ShortestPath dijkstra(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& start,
                      const Cell& goal, const NeighbourhoodSpec& spec = {});
/// The same over a prepared neighbourhood (e.g. a car's primitives).
ShortestPath dijkstra(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& start,
                      const Cell& goal, const Neighbourhood& nb);
/// The length of the shortest path from `from` to every cell (dense Indexer order; infinity:
/// none), over the same moves.
std::vector<double> distances(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& from, const Neighbourhood& nb);
/// The largest minimum clearance any path from start to goal over the same moves can have (a
/// bottleneck search: the widest path), with `clearance` per cell (dense Indexer order, e.g.
/// clearances()); 0 when there is no path. No planner can keep a row's minimum clearance above
/// it (docs/models.md, shunting-margin).
double widest_clearance(const Shape& shape, std::span<const std::uint8_t> blocked, std::span<const double> clearance,
                        const Cell& start, const Cell& goal, const Neighbourhood& nb);

}  // namespace binn::lattice
