#include "binn/lattice/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "binn/lattice/error.hpp"

namespace binn::lattice {

// --- DynamicPlanner -------------------------------------------------------------------------

DynamicPlanner::DynamicPlanner(const Shape& shape, const ModelParams& model, const NeighbourhoodSpec& nb, int threads)
    : net_(shape, model, nb), blocked_(shape.cells(), 0) {
  net_.set_threads(threads);
}

DynamicPlanner::DynamicPlanner(const Shape& shape, const ModelParams& model, Neighbourhood nb, int threads)
    : net_(shape, model, std::move(nb)), blocked_(shape.cells(), 0) {
  net_.set_threads(threads);
}

void DynamicPlanner::set_blocked(std::span<const std::uint8_t> blocked) {
  if (blocked.size() != blocked_.size())
    throw ParameterError("obstacles: " + std::to_string(blocked.size()) + " cells given, lattice has " +
                         std::to_string(blocked_.size()));
  const Indexer ix(net_.shape());
  std::vector<Cell> freed;
  for (std::size_t i = 0; i < blocked.size(); ++i) {
    const std::uint8_t b = blocked[i] ? 1 : 0;
    if (b == blocked_[i]) continue;
    blocked_[i] = b;
    const Cell c = ix.cell(static_cast<std::int64_t>(i));
    net_.set_obstacle(c, b != 0);
    if (!b) freed.push_back(c);
  }
  if (net_.params().freed == ModelParams::Freed::Reset) net_.rest(freed);
}

void DynamicPlanner::apply_changes(std::span<const std::int64_t> changed, std::span<const std::uint8_t> blocked) {
  const Indexer ix(net_.shape());
  std::vector<Cell> freed;
  for (const auto c : changed) {
    const auto i = static_cast<std::size_t>(c);
    const bool was = blocked_[i] != 0;
    blocked_[i] = blocked[i] ? 1 : 0;
    const Cell cell = ix.cell(c);
    net_.set_obstacle(cell, blocked_[i] != 0);
    if (was && !blocked_[i]) freed.push_back(cell);
  }
  if (net_.params().freed == ModelParams::Freed::Reset) net_.rest(freed);  // no stalling wake
}

std::vector<Cell> blocked_cells(const Shape& shape, std::span<const std::uint8_t> blocked) {
  const Indexer ix(shape);
  std::vector<Cell> out;
  for (std::size_t i = 0; i < blocked.size(); ++i)
    if (blocked[i]) out.push_back(ix.cell(static_cast<std::int64_t>(i)));
  return out;
}

void DynamicPlanner::set_targets(std::span<const Cell> targets) {
  for (const auto& c : targets_)
    if (std::find(targets.begin(), targets.end(), c) == targets.end()) net_.set_target(c, false);
  for (const auto& c : targets)
    if (std::find(targets_.begin(), targets_.end(), c) == targets_.end()) net_.set_target(c, true);
  targets_.assign(targets.begin(), targets.end());
}

void DynamicPlanner::integrate(double duration, double max_step) {
  if (!(max_step > 0.0)) throw ParameterError("integration step must be > 0");
  while (duration > 1e-12) {
    const double h = std::min(duration, max_step);
    net_.step(h);
    duration -= h;
  }
}

DynamicPlanner::Decision DynamicPlanner::cycle(double dt, double max_step, const std::optional<Cell>& from, const Neighbourhood* rule) {
  integrate(dt, max_step);
  Decision d;
  if (!from) return d;
  d.move = next_move(*from);
  d.broke_rule = rule && !d.move.stay() && !connecting_offset(net_.shape(), *rule, *from, d.move.to);
  return d;
}

// --- Route ---------------------------------------------------------------------------------

namespace {

double seg_len(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]));
}

double route_length(const Route& r) {
  double L = 0;
  for (std::size_t i = 1; i < r.points.size(); ++i) L += seg_len(r.points[i - 1], r.points[i]);
  return L;
}

// Position at arc length s along the open polyline (clamped to [0, L]).
std::array<double, 3> along(const Route& r, double s) {
  for (std::size_t i = 1; i < r.points.size(); ++i) {
    const double l = seg_len(r.points[i - 1], r.points[i]);
    if (s <= l && l > 0) {
      const double f = s / l;
      std::array<double, 3> p{};
      for (int a = 0; a < 3; ++a) p[a] = r.points[i - 1][a] + f * (r.points[i][a] - r.points[i - 1][a]);
      return p;
    }
    s -= l;
  }
  return r.points.back();
}

}  // namespace

std::array<double, 3> Route::at(double t) const {
  BINN_ASSERT(!points.empty());
  const double L = route_length(*this);
  if (points.size() == 1 || L <= 0 || speed <= 0 || t <= delay) return points.front();
  double s = (t - delay) * speed;
  switch (mode) {
    case Mode::Once: s = std::min(s, L); break;
    case Mode::Loop: {
      // A loop closes back to the first point.
      const double closing = seg_len(points.back(), points.front());
      const double P = L + closing;
      s = std::fmod(s, P);
      if (s > L) {
        const double f = closing > 0 ? (s - L) / closing : 0.0;
        std::array<double, 3> p{};
        for (int a = 0; a < 3; ++a) p[a] = points.back()[a] + f * (points.front()[a] - points.back()[a]);
        return p;
      }
      break;
    }
    case Mode::BackAndForth: {
      s = std::fmod(s, 2 * L);
      if (s > L) s = 2 * L - s;
      break;
    }
  }
  return along(*this, s);
}

Cell Route::cell_at(double t) const {
  const auto p = at(t);
  return {static_cast<int>(std::lround(p[0])), static_cast<int>(std::lround(p[1])), static_cast<int>(std::lround(p[2]))};
}

double Route::end_time() const {
  if (points.size() < 2 || speed <= 0) return delay;
  return delay + route_length(*this) / speed;
}

// --- Scene ---------------------------------------------------------------------------------

namespace {

std::string cell_text(const Cell& c, int axes) {
  std::ostringstream s;
  s << '(';
  for (int a = 0; a < axes; ++a) s << (a ? "," : "") << c[a];
  s << ')';
  return s.str();
}

void check_route(const Route& r, const std::string& what) {
  if (r.points.empty()) throw ParameterError(what + ": route has no points");
  if (!(std::isfinite(r.speed) && r.speed >= 0)) throw ParameterError(what + ": speed must be >= 0");
  if (!(std::isfinite(r.delay) && r.delay >= 0)) throw ParameterError(what + ": delay must be >= 0");
}

}  // namespace

void Scene::validate() const {
  model.validate();
  const int F = shape.axes();
  if (!shape.contains(robot.start))
    throw ParameterError("robot start " + cell_text(robot.start, F) + " is outside the " + shape.describe() + " lattice");
  if (!(std::isfinite(robot.speed) && robot.speed > 0)) throw ParameterError("robot speed must be > 0");
  if (!(dt > 0 && dt <= 1.0)) throw ParameterError("dt must be in (0, 1]");
  if (!(duration > 0 && std::isfinite(duration))) throw ParameterError("duration must be > 0");
  if (!(catch_distance >= 0 && std::isfinite(catch_distance))) throw ParameterError("catch distance must be >= 0");
  for (const auto& c : static_obstacles)
    if (!shape.contains(c)) throw ParameterError("static obstacle " + cell_text(c, F) + " is outside the lattice");
  for (std::size_t i = 0; i < moving_obstacles.size(); ++i)
    check_route(moving_obstacles[i].route, "moving obstacle " + std::to_string(i));
  for (std::size_t i = 0; i < targets.size(); ++i) check_route(targets[i].route, "target " + std::to_string(i));
  for (std::size_t i = 0; i < events.size(); ++i) {
    const auto& e = events[i];
    if (!e.on_enter && !(e.at >= 0)) throw ParameterError("event " + std::to_string(i) + ": needs a time >= 0 or a region");
    for (const auto* list : {&e.add_obstacles, &e.remove_obstacles})
      for (const auto& c : *list)
        if (!shape.contains(c))
          throw ParameterError("event " + std::to_string(i) + ": obstacle " + cell_text(c, F) + " is outside the lattice");
  }
  if (targets.empty()) throw ParameterError("scene has no target");
  if (std::find(static_obstacles.begin(), static_obstacles.end(), robot.start) != static_obstacles.end())
    throw ParameterError("robot start " + cell_text(robot.start, F) + " is inside an obstacle");
}

double SceneResult::mean_clearance() const {
  double s = 0;
  for (const auto& p : robot) s += p.clearance;
  return robot.empty() ? 0.0 : s / static_cast<double>(robot.size());
}

bool SceneResult::any_caught() const {
  return std::any_of(caught.begin(), caught.end(), [](int c) { return c >= 0; });
}

bool SceneResult::all_caught() const {
  return std::all_of(caught.begin(), caught.end(), [](int c) { return c >= 0; });
}

double clearance(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& c) {
  const Indexer ix(shape);
  const int F = shape.axes();
  double best = std::numeric_limits<double>::infinity();
  int maxr = 0;
  for (int a = 0; a < F; ++a) maxr = std::max(maxr, shape.size(a));
  for (int r = 0; r <= maxr; ++r) {
    if (best <= r * 1.0) break;  // every cell of a larger ring is at least r away (unit cells)
    // Cells of the box ring at Chebyshev radius r.
    const int zr = F > 2 ? r : 0;
    for (int dz = -zr; dz <= zr; ++dz)
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;
          const Cell q = shape.wrap({c[0] + dx, c[1] + dy, c[2] + dz});
          if (!shape.contains(q) || !blocked[ix.index(q)]) continue;
          double d2 = 0;
          const int dd[3] = {dx, dy, dz};
          for (int a = 0; a < F; ++a) d2 += dd[a] * dd[a];
          best = std::min(best, std::sqrt(d2));
        }
  }
  return best;
}

namespace {

// The 1-D squared distance transform of f (n samples) into d: d[q] = min_p (q − p)² + f[p]
// (Felzenszwalb and Huttenlocher's lower envelope of parabolas). v, z: scratch of n and n + 1.
void distance_1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = ((f[q] + 1.0 * q * q) - (f[v[k]] + 1.0 * v[k] * v[k])) / (2.0 * q - 2.0 * v[k]);
    while (s <= z[k]) {
      --k;
      s = ((f[q] + 1.0 * q * q) - (f[v[k]] + 1.0 * v[k] * v[k])) / (2.0 * q - 2.0 * v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = (1.0 * q - v[k]) * (1.0 * q - v[k]) + f[v[k]];
  }
}

// The same where every f[p] is 0 (an obstacle) or `far` (the first axis' pass): the squared
// distance to the nearest 0 before or after q, in two scans — what distance_1d gives there
// (a parabola over `far` never reaches below one over a 0: `far` exceeds every n²), without
// its division per sample.
void distance_1d_binary(const double* f, int n, double* d, double far) {
  int last = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == 0.0) last = q;
    d[q] = last < 0 ? far : 1.0 * (q - last) * (q - last);
  }
  int next = -1;
  for (int q = n - 1; q >= 0; --q) {
    if (f[q] == 0.0) next = q;
    if (next >= 0) d[q] = std::min(d[q], 1.0 * (next - q) * (next - q));
  }
}

}  // namespace

std::vector<double> clearances(const Shape& shape, std::span<const std::uint8_t> blocked, int threads) {
  const Indexer ix(shape);
  const int F = shape.axes();
  // Squared distances; "no obstacle yet" is a large finite value (the envelope needs finite
  // arithmetic): no lattice is near 1e15 cells across.
  constexpr double kFar = 1e30;
  std::vector<double> g(shape.cells());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = blocked[i] ? 0.0 : kFar;
  for (int a = 0; a < F; ++a) {
    const int n = shape.size(a);
    const bool periodic = shape.axis(a).periodic;
    const int m = periodic ? 3 * n : n;  // a periodic line three times over: the middle copy sees both wraps
    const std::int64_t stride = ix.stride(a);
    // Every line along axis a: from each cell with coordinate 0 on it, the other axes' every
    // value (visited directly: finding them among all cells by a coordinate division per cell
    // took 1.3 of a 256 × 256 map's 2.9 ms). Lines are independent: on `threads` threads each
    // takes a contiguous block of them (neighbouring columns share cache lines).
    const int e0 = a == 0 ? 1 : ix.extent(0), e1 = a == 1 ? 1 : ix.extent(1), e2 = a == 2 ? 1 : ix.extent(2);
    const std::int64_t lines = std::int64_t{e0} * e1 * e2;
#pragma omp parallel num_threads(threads) if (threads > 1 && lines > 1)
    {
      std::vector<double> f(static_cast<std::size_t>(m)), d(static_cast<std::size_t>(m)), z(static_cast<std::size_t>(m) + 1);
      std::vector<int> v(static_cast<std::size_t>(m));
#pragma omp for schedule(static)
      for (std::int64_t l = 0; l < lines; ++l) {
        const auto c0 = static_cast<int>(l % e0), c1 = static_cast<int>((l / e0) % e1), c2 = static_cast<int>(l / (std::int64_t{e0} * e1));
        const auto start = static_cast<std::size_t>(ix.index({c0, c1, c2}));
        for (int r = 0; r < m; r += n)  // the line once, or three times over (no modulo per cell)
          for (int q = 0; q < n; ++q) f[static_cast<std::size_t>(r + q)] = g[start + static_cast<std::size_t>(q * stride)];
        if (a == 0) distance_1d_binary(f.data(), m, d.data(), kFar);
        else distance_1d(f.data(), m, d.data(), v.data(), z.data());
        const int off = periodic ? n : 0;
        for (int q = 0; q < n; ++q) g[start + static_cast<std::size_t>(q * stride)] = d[static_cast<std::size_t>(q + off)];
      }
    }
  }
  for (auto& x : g) x = x >= kFar / 2 ? std::numeric_limits<double>::infinity() : std::sqrt(x);
  return g;
}

SceneResult run_scene(const Scene& sc) {
  sc.validate();
  const Shape& shape = sc.shape;
  const Indexer ix(shape);
  DynamicPlanner planner = sc.car ? DynamicPlanner(shape, sc.model, Neighbourhood::car(shape, *sc.car))
                                  : DynamicPlanner(shape, sc.model, sc.neighbourhood);
  // A car's motion rule, held apart from its planner's lattice (binn-robot's check).
  const std::optional<Neighbourhood> rule = sc.car ? std::optional<Neighbourhood>(Neighbourhood::car(shape, *sc.car)) : std::nullopt;
  std::vector<std::uint8_t> fixed(shape.cells(), 0), now(shape.cells(), 0);
  for (const auto& c : sc.static_obstacles) fixed[ix.index(c)] = 1;

  SceneResult res;
  const std::size_t nt = sc.targets.size();
  res.targets.resize(nt);
  res.caught.assign(nt, -1);
  res.catch_time.assign(nt, std::numeric_limits<double>::infinity());
  std::vector<bool> present(nt, true);

  res.event_time.assign(sc.events.size(), std::numeric_limits<double>::infinity());
  Cell robot = sc.robot.start;
  // Static ∪ moving obstacles at time t.
  auto occupancy_at = [&](double t, std::vector<std::uint8_t>& out) {
    out = fixed;
    for (const auto& mo : sc.moving_obstacles) {
      const Cell o = mo.route.cell_at(t);
      for (const auto& d : mo.cells) {
        const Cell c = shape.wrap({o[0] + d[0], o[1] + d[1], o[2] + d[2]});
        if (shape.contains(c)) out[ix.index(c)] = 1;
      }
    }
  };
  occupancy_at(0.0, now);
  if (now[ix.index(robot)]) throw ParameterError("robot start is inside an obstacle at t = 0");
  res.robot.push_back({0.0, robot, clearance(shape, now, robot)});
  const double move_period = 1.0 / sc.robot.speed;
  double next_move = move_period;
  bool in_obstacle = false;
  const long total_steps = std::lround(sc.duration / sc.dt);

  for (long k = 0; k <= total_steps; ++k) {
    const double t = static_cast<double>(k) * sc.dt;
    // Events, then the scene at time t: obstacles, present targets.
    for (std::size_t e = 0; e < sc.events.size(); ++e) {
      const SceneEvent& ev = sc.events[e];
      if (std::isfinite(res.event_time[e])) continue;
      bool fire = t >= ev.at;
      if (ev.on_enter) {
        bool inside = true;
        for (int a = 0; a < shape.axes(); ++a) inside = inside && robot[a] >= ev.region_lo[a] && robot[a] <= ev.region_hi[a];
        fire = fire || inside;
      }
      if (!fire) continue;
      res.event_time[e] = t;
      for (const auto& c : ev.add_obstacles) fixed[ix.index(c)] = 1;
      for (const auto& c : ev.remove_obstacles) fixed[ix.index(c)] = 0;
    }
    occupancy_at(t, now);
    std::vector<Cell> tcells;
    for (std::size_t i = 0; i < nt; ++i) {
      if (present[i] && t >= sc.targets[i].vanish_at) present[i] = false;
      if (!present[i]) continue;
      const Cell c = shape.wrap(sc.targets[i].route.cell_at(t));
      if (!shape.contains(c)) continue;
      if (res.targets[i].empty() || res.targets[i].back().cell != c) res.targets[i].push_back({t, c});
      tcells.push_back(c);
    }
    planner.set_blocked(now);
    planner.set_targets(tcells);

    // The planning loop's cycle (binn-robot's): the lattice integrated over the step with the
    // scene of now, then — the robot moves every 1/v — the next move.
    const bool due = t + 1e-9 >= next_move;
    const auto decision = planner.cycle(sc.dt, sc.dt, due ? std::optional<Cell>(robot) : std::nullopt, rule ? &*rule : nullptr);
    if (due) {
      next_move += move_period;
      const Move m = decision.broke_rule ? Move{robot, -1} : decision.move;
      res.broken_moves += decision.broke_rule;
      if (!m.stay()) {
        res.length += planner.network().neighbourhood().offsets(robot[2])[m.offset].distance;
        robot = m.to;
        ++res.steps;
        res.robot.push_back({t, robot, clearance(shape, now, robot)});
      }
    }
    // Collisions: the robot's cell became (or was moved into) an obstacle.
    const bool hit = now[ix.index(robot)] != 0;
    if (hit && !in_obstacle) ++res.collisions;
    in_obstacle = hit;
    if (!res.robot.empty()) res.min_clearance = std::min(res.min_clearance, res.robot.back().clearance);
    // Catches.
    for (std::size_t i = 0; i < nt; ++i) {
      if (!present[i] || res.caught[i] >= 0) continue;
      const Cell tc = shape.wrap(sc.targets[i].route.cell_at(t));
      double d2 = 0;
      for (int a = 0; a < shape.axes(); ++a) {
        int d = std::abs(tc[a] - robot[a]);
        if (shape.axis(a).periodic) d = std::min(d, shape.size(a) - d);
        d2 += double(d) * double(d);
      }
      if (d2 <= sc.catch_distance * sc.catch_distance + 1e-9) {
        res.caught[i] = static_cast<int>(res.robot.size()) - 1;
        res.catch_time[i] = t;
        if (sc.targets[i].vanish_when_caught) present[i] = false;
      }
    }
    res.end_time = t;
    const bool done = sc.goal == Scene::Goal::All ? res.all_caught() : res.any_caught();
    if (sc.stop_when_done && done) break;
  }
  return res;
}

}  // namespace binn::lattice
