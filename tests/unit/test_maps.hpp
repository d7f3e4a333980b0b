#pragma once
// Small maps the engine tests share: the thesis' U-trap and maze, seeded random grids.

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace binn::test {

struct Grid {
  int w{0}, h{0};
  std::vector<std::uint8_t> blocked;
  void set(int x, int y) { blocked[static_cast<std::size_t>(y) * w + x] = 1; }
  bool at(int x, int y) const { return blocked[static_cast<std::size_t>(y) * w + x] != 0; }
};

inline Grid from_rows(const std::vector<std::string>& rows) {
  Grid g{static_cast<int>(rows[0].size()), static_cast<int>(rows.size()), {}};
  g.blocked.assign(static_cast<std::size_t>(g.w) * g.h, 0);
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x)
      if (rows[y][x] == '#') g.set(x, y);
  return g;
}

/// Fig. 2.1: a 30x30 workspace with a concave U whose opening faces the robot.
inline Grid u_trap() {
  Grid g{30, 30, std::vector<std::uint8_t>(900, 0)};
  for (int x = 8; x <= 21; ++x) g.set(x, 20);     // bottom of the U
  for (int y = 9; y <= 20; ++y) { g.set(8, y); g.set(21, y); }  // its sides
  return g;
}

/// Fig. 2.2 stand-in: a perfect 8x8-cell maze on 17x17 neurons (walls on even rows/columns),
/// carved by a seeded depth-first search, so exactly one path joins any two cells.
inline Grid maze17(unsigned seed = 1999) {
  Grid g{17, 17, std::vector<std::uint8_t>(289, 1)};
  std::mt19937 rng(seed);
  std::vector<int> stack{0};
  std::vector<bool> seen(64, false);
  seen[0] = true;
  g.blocked[1 * 17 + 1] = 0;
  while (!stack.empty()) {
    const int c = stack.back(), cx = c % 8, cy = c / 8;
    std::vector<int> next;
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& e : d) {
      const int nx = cx + e[0], ny = cy + e[1];
      if (nx >= 0 && ny >= 0 && nx < 8 && ny < 8 && !seen[ny * 8 + nx]) next.push_back(ny * 8 + nx);
    }
    if (next.empty()) { stack.pop_back(); continue; }
    const int n = next[rng() % next.size()], nx = n % 8, ny = n / 8;
    g.blocked[(2 * ny + 1) * 17 + (2 * nx + 1)] = 0;
    g.blocked[(cy + ny + 1) * 17 + (cx + nx + 1)] = 0;  // the wall between
    seen[n] = true;
    stack.push_back(n);
  }
  return g;
}

/// Seeded random occupancy of any lattice size (dense; 1 = blocked with probability density).
inline std::vector<std::uint8_t> random_occupancy(std::size_t cells, double density, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution b(density);
  std::vector<std::uint8_t> occ(cells);
  for (auto& c : occ) c = b(rng) ? 1 : 0;
  return occ;
}

inline Grid random_grid(int w, int h, double density, unsigned seed) {
  Grid g{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0)};
  std::mt19937 rng(seed);
  std::bernoulli_distribution b(density);
  for (auto& c : g.blocked) c = b(rng) ? 1 : 0;
  return g;
}

/// A seeded query on g: a free start, then a different free goal, each drawn until free (x, y, 0).
struct Query {
  std::array<int, 3> start, goal;
};
inline Query random_query(const Grid& g, std::mt19937& rng) {
  Query q{};
  do q.start = {int(rng() % unsigned(g.w)), int(rng() % unsigned(g.h)), 0};
  while (g.at(q.start[0], q.start[1]));
  do q.goal = {int(rng() % unsigned(g.w)), int(rng() % unsigned(g.h)), 0};
  while (g.at(q.goal[0], q.goal[1]) || q.goal == q.start);
  return q;
}

/// The engine tests' random workload: seeded 32x32 maps (seeds 1-10, 20 % obstacles), 8 queries
/// on each (the query generator seeded with seed * salt); f(grid, seed, query, start, goal).
template <class F>
void for_random_queries(unsigned salt, F&& f) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Grid g = random_grid(32, 32, 0.2, seed);
    std::mt19937 rng(seed * salt);
    for (int k = 0; k < 8; ++k) {
      const Query q = random_query(g, rng);
      f(g, seed, k, q.start, q.goal);
    }
  }
}

}  // namespace binn::test
