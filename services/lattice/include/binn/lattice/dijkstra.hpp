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

}  // namespace binn::lattice
