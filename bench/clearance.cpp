// Clearance on generated maps (issue 20 item 1, docs/models.md "shunting-margin"): each
// clearance model against the thesis' shunting model, and the widest path's bottleneck (the
// largest minimum clearance any path between the row's ends has: no planner keeps more).
//   build/bench/binn_clearance          both map kinds
//   build/bench/binn_clearance rooms    60 x 60: 4 x 4 rooms, doors 2-4 cells wide, 3 % blocks
//   build/bench/binn_clearance random   40 x 40, 15 % blocked cells
// 40 seeded maps each; start and goal 3 cells or more from any obstacle, half the map apart.
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "binn/lattice/dijkstra.hpp"
#include "binn/lattice/planner.hpp"
#include "binn/lattice/scene.hpp"
#include "binn/lattice/statistics.hpp"

using namespace binn::lattice;

namespace {

std::vector<std::uint8_t> rooms(int n, std::mt19937& g) {
  std::vector<std::uint8_t> o(static_cast<std::size_t>(n * n), 0);
  const int R = 15;
  const auto at = [&](int x, int y) -> std::uint8_t& { return o[static_cast<std::size_t>(y * n + x)]; };
  for (int k = R; k < n; k += R)
    for (int i = 0; i < n; ++i) at(i, k) = at(k, i) = 1;
  std::uniform_int_distribution<int> pos(2, R - 5), wid(2, 4);
  for (int a = R; a < n; a += R)
    for (int b = 0; b < n; b += R) {
      int p = b + pos(g), w = wid(g);
      for (int q = p; q < p + w && q < n; ++q) at(q, a) = 0;  // a door in the wall y = a
      p = b + pos(g), w = wid(g);
      for (int q = p; q < p + w && q < n; ++q) at(a, q) = 0;  // and in the wall x = a
    }
  std::bernoulli_distribution block(0.03);
  for (auto& c : o)
    if (block(g)) c = 1;
  return o;
}

std::vector<std::uint8_t> scattered(int n, std::mt19937& g) {
  std::vector<std::uint8_t> o(static_cast<std::size_t>(n * n), 0);
  std::bernoulli_distribution block(0.15);
  for (auto& c : o) c = block(g) ? 1 : 0;
  return o;
}

void run(const std::string& kind) {
  const int n = kind == "rooms" ? 60 : 40;
  const Shape s = Shape::grid2d(n, n);
  std::vector<std::pair<std::string, ModelParams>> models;
  for (const Model m : {Model::Shunting, Model::ShuntingClearance, Model::ShuntingMargin}) {
    ModelParams p;
    p.model = m;
    models.emplace_back(to_string(m), p);
  }
  struct Sums {
    std::vector<double> min_clear, mean_clear, ratio;
    int reached = 0, at_widest = 0;
  };
  std::vector<Sums> sums(models.size());
  std::vector<double> widest;
  int rows = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    std::mt19937 g(seed);
    const auto occ = kind == "rooms" ? rooms(n, g) : scattered(n, g);
    const auto cl = clearances(s, occ);
    std::uniform_int_distribution<int> u(0, n - 1);
    const auto clear_at = [&](const Cell& c) { return cl[static_cast<std::size_t>(c[1] * n + c[0])]; };
    Cell a{}, b{};
    int tries = 0;
    do {
      a = {u(g), u(g), 0}, b = {u(g), u(g), 0};
    } while (++tries < 10000 && (clear_at(a) < 3 || clear_at(b) < 3 || std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) < n / 2));
    PlanOptions o;
    const ShortestPath best = dijkstra(s, occ, a, b, o.neighbourhood);
    if (!best.found) continue;
    ++rows;
    const double w = widest_clearance(s, occ, cl, a, b, Neighbourhood(s, o.neighbourhood));
    widest.push_back(w);
    for (std::size_t i = 0; i < models.size(); ++i) {
      o.model = models[i].second;
      const PlanResult r = plan(s, occ, a, b, o);
      if (!r.reached) continue;
      Sums& m = sums[i];
      ++m.reached;
      if (r.min_clearance >= w - 1e-9) ++m.at_widest;
      m.min_clear.push_back(r.min_clearance);
      m.mean_clear.push_back(r.mean_clearance);
      m.ratio.push_back(r.length / best.length);
    }
  }
  std::printf("%s (%d x %d, %d rows): the widest path's minimum clearance, median %.3f\n", kind.c_str(), n, n, rows,
              percentile(widest, 0.5));
  for (std::size_t i = 0; i < models.size(); ++i) {
    const Sums& m = sums[i];
    std::printf("  %-20s reached %2d/%d  at the widest %2d  min clearance median %.3f  mean clearance median %.3f  ratio median %.3f max %.3f\n",
                models[i].first.c_str(), m.reached, rows, m.at_widest, percentile(m.min_clear, 0.5),
                percentile(m.mean_clear, 0.5), percentile(m.ratio, 0.5), percentile(m.ratio, 1.0));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string only = argc > 1 ? argv[1] : "";
  for (const char* kind : {"rooms", "random"})
    if (only.empty() || only == kind) run(kind);
}
