#include "binn/lattice/dijkstra.hpp"

#include <cmath>
#include <limits>
#include <queue>

#include "binn/lattice/error.hpp"

namespace binn::lattice {

ShortestPath dijkstra(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& start,
                      const Cell& goal, const NeighbourhoodSpec& spec) {
  return dijkstra(shape, blocked, start, goal, Neighbourhood(shape, spec));
}

ShortestPath dijkstra(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& start,
                      const Cell& goal, const Neighbourhood& nb) {
  const NeighbourhoodSpec& spec = nb.spec();
  const Indexer ix(shape);
  if (blocked.size() != ix.total()) throw ParameterError("dijkstra: occupancy size does not match the lattice");
  auto is_blocked = [&](const Cell& c) { return blocked[ix.index(c)] != 0; };
  std::vector<double> dist(ix.total(), std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> parent(ix.total(), -1);
  using Item = std::pair<double, std::int64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  ShortestPath out;
  if (!shape.contains(start) || !shape.contains(goal) || is_blocked(start) || is_blocked(goal)) return out;
  dist[ix.index(start)] = 0.0;
  open.push({0.0, ix.index(start)});
  const auto gi = ix.index(goal);
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    if (i == gi) break;
    const Cell c = ix.cell(i);
    for (const auto& o : nb.offsets(c[2])) {
      const Cell j = shifted(shape, c, o.delta);
      if (!shape.contains(j) || is_blocked(j) || !between_clear(shape, c, o, spec.corner_cutting, is_blocked))
        continue;
      const auto ji = ix.index(j);
      if (d + o.distance < dist[ji]) {
        dist[ji] = d + o.distance;
        parent[ji] = i;
        open.push({dist[ji], ji});
      }
    }
  }
  if (!std::isfinite(dist[gi])) return out;
  out.found = true;
  out.length = dist[gi];
  for (std::int64_t i = gi; i >= 0; i = parent[i]) out.path.insert(out.path.begin(), ix.cell(i));
  return out;
}

}  // namespace binn::lattice
