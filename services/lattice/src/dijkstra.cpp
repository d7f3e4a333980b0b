#include "binn/lattice/dijkstra.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "binn/lattice/error.hpp"

namespace binn::lattice {

ShortestPath dijkstra(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& start,
                      const Cell& goal, const NeighbourhoodSpec& spec) {
  return dijkstra(shape, blocked, start, goal, Neighbourhood(shape, spec));
}

namespace {

// f(j, index of j, offset) for every legal move from c: in the lattice, onto a free cell, and
// past free side cells unless the spec allows corner cutting (the network's move rule).
template <class Blocked, class F>
void each_move(const Shape& shape, const Indexer& ix, const Neighbourhood& nb, const Blocked& is_blocked, const Cell& c, F&& f) {
  const bool cut = nb.spec().corner_cutting;
  for (const auto& o : nb.offsets(c[2])) {
    const Cell j = shifted(shape, c, o.delta);
    if (!shape.contains(j) || is_blocked(j) || !between_clear(shape, c, o, cut, is_blocked)) continue;
    f(ix.index(j), o);
  }
}

// Dijkstra from `start` over the legal moves; stops once `stop` (a flat index, or -1: none) is
// settled. dist: per cell (inf: not reached), parent: per cell (-1: none).
void search(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& start, const Neighbourhood& nb,
            std::int64_t stop, std::vector<double>& dist, std::vector<std::int64_t>& parent) {
  const Indexer ix(shape);
  if (blocked.size() != ix.total()) throw ParameterError("dijkstra: occupancy size does not match the lattice");
  auto is_blocked = [&](const Cell& c) { return blocked[ix.index(c)] != 0; };
  dist.assign(ix.total(), std::numeric_limits<double>::infinity());
  parent.assign(ix.total(), -1);
  if (!shape.contains(start) || is_blocked(start)) return;
  using Item = std::pair<double, std::int64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[ix.index(start)] = 0.0;
  open.push({0.0, ix.index(start)});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    if (i == stop) break;
    each_move(shape, ix, nb, is_blocked, ix.cell(i), [&](std::int64_t ji, const Offset& o) {
      if (d + o.distance < dist[ji]) {
        dist[ji] = d + o.distance;
        parent[ji] = i;
        open.push({dist[ji], ji});
      }
    });
  }
}

}  // namespace

ShortestPath dijkstra(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& start,
                      const Cell& goal, const Neighbourhood& nb) {
  const Indexer ix(shape);
  if (blocked.size() != ix.total()) throw ParameterError("dijkstra: occupancy size does not match the lattice");
  ShortestPath out;
  if (!shape.contains(goal) || blocked[ix.index(goal)]) return out;
  std::vector<double> dist;
  std::vector<std::int64_t> parent;
  const auto gi = ix.index(goal);
  search(shape, blocked, start, nb, gi, dist, parent);
  if (!std::isfinite(dist[gi])) return out;
  out.found = true;
  out.length = dist[gi];
  for (std::int64_t i = gi; i >= 0; i = parent[i]) out.path.insert(out.path.begin(), ix.cell(i));
  return out;
}

std::vector<double> distances(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& from, const Neighbourhood& nb) {
  std::vector<double> dist;
  std::vector<std::int64_t> parent;
  search(shape, blocked, from, nb, -1, dist, parent);
  return dist;
}

double widest_clearance(const Shape& shape, std::span<const std::uint8_t> blocked, std::span<const double> clearance,
                        const Cell& start, const Cell& goal, const Neighbourhood& nb) {
  const Indexer ix(shape);
  if (blocked.size() != ix.total() || clearance.size() != ix.total())
    throw ParameterError("widest_clearance: occupancy or clearance size does not match the lattice");
  auto is_blocked = [&](const Cell& c) { return blocked[ix.index(c)] != 0; };
  if (!shape.contains(start) || !shape.contains(goal) || is_blocked(start) || is_blocked(goal)) return 0.0;
  // Dijkstra on the bottleneck: a cell's key is the smallest clearance on the best way to it,
  // largest first.
  std::vector<double> best(ix.total(), -1.0);
  using Item = std::pair<double, std::int64_t>;
  std::priority_queue<Item> open;
  const auto si = ix.index(start), gi = ix.index(goal);
  best[si] = clearance[si];
  open.push({best[si], si});
  while (!open.empty()) {
    const auto [b, i] = open.top();
    open.pop();
    if (b < best[i]) continue;
    if (i == gi) return b;
    each_move(shape, ix, nb, is_blocked, ix.cell(i), [&](std::int64_t ji, const Offset&) {
      const double bj = std::min(b, clearance[static_cast<std::size_t>(ji)]);
      if (bj > best[static_cast<std::size_t>(ji)]) {
        best[static_cast<std::size_t>(ji)] = bj;
        open.push({bj, ji});
      }
    });
  }
  return 0.0;
}

}  // namespace binn::lattice
