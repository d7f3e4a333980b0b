// The far field (issue 20, item 3; ModelParams::far_field, docs/numerics.md "Reach at any
// distance"): activity below the number type's range is carried as its logarithm.
//
// FarField.*: the log-form values agree with the landscape double holds exactly, for every
// model, at steady state and step by step (the kernels' values above τ_lo are untouched).
// Reach.*: robots reach targets the thesis' landscape cannot (it underflows to exactly 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "binn/lattice/network.hpp"
#include "binn/lattice/planner.hpp"
#include "binn/lattice/scene.hpp"
#include "movingai.hpp"

namespace binn::lattice {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A seeded 160×40 map with 8 % obstacles and the target at its left edge: far enough for
// float to underflow (its landscape is exactly zero beyond ~40 cells), near enough for double
// to hold every cell exactly.
std::vector<std::uint8_t> sparse_map(const Shape& s, const Cell& target) {
  std::mt19937 rng(20);
  std::bernoulli_distribution obstacle(0.08);
  std::vector<std::uint8_t> b(s.cells(), 0);
  const Indexer ix(s);
  for (int y = 0; y < s.size(1); ++y)
    for (int x = 0; x < s.size(0); ++x)
      if (Cell{x, y, 0} != target && obstacle(rng)) b[static_cast<std::size_t>(ix.index({x, y, 0}))] = 1;
  return b;
}

template <class T>
void settle(Network<T>& net, int steps, double h) {
  for (int i = 0; i < steps; ++i) net.step(h, -1.0);
}

struct Compared {
  double worst{0};   // largest |ln m_float − ln m_double| over the cells double holds
  int far{0};        // of them, cells float holds only in its far field
  int mismatched{0}; // cells where one is zero (−∞) and the other is not
};

// Float with the far field against double without it, cell by cell, over the cells where
// double's magnitude is above 1e-250 (far above its own smallest normal: exact there).
Compared compare(const Network<float>& f, const Network<double>& d, const Shape& s) {
  Compared c;
  for (int y = 0; y < s.size(1); ++y)
    for (int x = 0; x < s.size(0); ++x) {
      const Cell cell{x, y, 0};
      const double ld = d.log_activity(cell), lf = f.log_activity(cell);
      if (ld < std::log(1e-250)) continue;
      if (!std::isfinite(lf)) {
        ++c.mismatched;
        continue;
      }
      c.worst = std::max(c.worst, std::abs(lf - ld));
      if (std::abs(static_cast<double>(f.activity(cell))) < 1e-30) ++c.far;
    }
  return c;
}

// Every model's far-field update (network_far.cpp: m' = (m + h·c·L)/(1 + h·a) in logs) gives,
// at steady state, the landscape double computes with the kernels themselves.
TEST(FarField, EveryModelsSteadyLandscapeMatchesDoubleBelowFloatsRange) {
  const Shape s = Shape::grid2d(160, 40);
  const Cell target{0, 20, 0};
  const auto sparse = sparse_map(s, target);
  const std::vector<std::uint8_t> empty(s.cells(), 0);
  for (const auto& info : models()) {
    SCOPED_TRACE(info.name);
    ModelParams p;
    p.model = info.model;
    p.A = 20, p.B = 1.5, p.D = 0.8;  // not the defaults (B = D = 1), so each constant of the far update shows
    if (p.model == Model::MaxLateral) p.lambda = 2.0;  // at the default 0.1 nothing underflows in 160 cells
    // The safety models wall every gap of the sparse map (docs/reproduction.md): open space.
    const bool safety = p.model == Model::Safety || p.model == Model::SafetyAdditive;
    const auto& blocked = safety ? empty : sparse;
    Network<float> f(s, p);
    p.far_field = false;
    Network<double> d(s, p);
    f.set_obstacles(blocked), d.set_obstacles(blocked);
    f.set_target(target, true), d.set_target(target, true);
    settle(f, 400, kSteadyStep);
    settle(d, 400, kSteadyStep);
    const Compared c = compare(f, d, s);
    EXPECT_EQ(c.mismatched, 0);
    if (p.model == Model::Glasius) {  // as printed, g saturates: a plateau at 1 (docs/models.md)
      EXPECT_EQ(c.far, 0);
    } else {
      EXPECT_GT(c.far, 1000) << "the map does not take float below its range";
    }
    EXPECT_LT(c.worst, 1e-3) << "ln activity differs by " << c.worst;
  }
}

// The transient: step by step at a finite h the far field follows double's landscape, and the
// wave still spreads one cell per step (a cell is non-zero from the step double's is).
TEST(FarField, TheTransientMatchesDoubleStepByStep) {
  const Shape s = Shape::grid2d(160, 40);
  const Cell target{0, 20, 0};
  const auto blocked = sparse_map(s, target);
  for (const Model m : {Model::Shunting, Model::ShuntingInhibitory, Model::Additive}) {
    ModelParams p;
    p.model = m;
    SCOPED_TRACE(to_string(m));
    Network<float> f(s, p);
    p.far_field = false;
    Network<double> d(s, p);
    f.set_obstacles(blocked), d.set_obstacles(blocked);
    f.set_target(target, true), d.set_target(target, true);
    for (int step = 1; step <= 120; ++step) {
      f.step(0.05, -1.0);
      d.step(0.05, -1.0);
      if (step % 30 != 0) continue;
      const Compared c = compare(f, d, s);
      EXPECT_EQ(c.mismatched, 0) << "step " << step;
      EXPECT_LT(c.worst, 1e-3) << "step " << step;
      // The front: where double is still exactly zero (not yet reached), so is float.
      int ahead = 0;
      for (int x = 0; x < s.size(0); ++x)
        if (d.activity({x, 20, 0}) == 0.0 && !blocked[static_cast<std::size_t>(20 * 160 + x)]) {
          EXPECT_EQ(f.log_activity({x, 20, 0}), -kInf) << "x " << x << " step " << step;
          ++ahead;
        }
      if (step <= 90) {
        EXPECT_GT(ahead, 0) << "step " << step << ": the wave crossed the map";
      }
      if (step == 120) {
        EXPECT_GT(c.far, 500);
      }
    }
  }
}

// The far update at a finite h runs its rows on the step's threads (Jacobi: every read is of
// the values before the pass): one thread and two give the same far field bit for bit, step
// by step, in 2-D and in 3-D (float, where most of the landscape is far).
TEST(FarField, TwoThreadsGiveTheSameFarFieldAsOne) {
  const Shape flat = Shape::grid2d(160, 40);
  const Shape cube({Axis{40, 1.0, false}, Axis{40, 1.0, false}, Axis{12, 0.5236, true}});
  for (const Shape& s : {flat, cube}) {
    ModelParams p;
    if (s.axes() == 3) p.A = 50;
    Network<float> one(s, p), two(s, p);
    one.set_threads(1, Network<float>::ThreadPolicy::Fixed);
    two.set_threads(2, Network<float>::ThreadPolicy::Fixed);
    const Cell target{0, 20, 0};
    const auto blocked = sparse_map(s, target);
    for (auto* n : {&one, &two}) {
      n->set_obstacles(blocked);
      n->set_target(target, true);
    }
    const Indexer ix(s);
    int far = 0;
    for (int step = 1; step <= 90; ++step) {
      one.step(0.05, -1.0);
      two.step(0.05, -1.0);
      if (step % 15 != 0) continue;
      for (std::int64_t i = 0; i < static_cast<std::int64_t>(s.cells()); ++i) {
        const Cell c = ix.cell(i);
        ASSERT_EQ(one.log_activity(c), two.log_activity(c)) << s.describe() << " step " << step << " cell " << i;
        if (std::isfinite(one.log_activity(c)) && std::abs(one.activity(c)) < 1e-30f) ++far;
      }
    }
    EXPECT_GT(far, 1000) << s.describe() << ": the far field was in play";
  }
}

// The thesis' landscape stays reachable: without the far field, float is exactly zero where
// double is not, and the robot does not move there.
TEST(FarField, OffKeepsTheThesisLandscapeThatUnderflows) {
  const Shape s = Shape::grid2d(160, 40);
  ModelParams p;
  p.far_field = false;
  Network<float> off(s, p);
  p.far_field = true;
  Network<float> on(s, p);
  for (auto* n : {&off, &on}) {
    n->set_target({0, 20, 0}, true);
    settle(*n, 300, kSteadyStep);
  }
  EXPECT_EQ(off.log_activity({150, 20, 0}), -kInf);
  EXPECT_TRUE(off.next_move({150, 20, 0}).stay());
  EXPECT_GT(on.log_activity({150, 20, 0}), -kInf);
  EXPECT_EQ(on.next_move({150, 20, 0}).to, (Cell{149, 20, 0}));
  // Where float holds the activity, both are the same network.
  EXPECT_EQ(on.activity({10, 20, 0}), off.activity({10, 20, 0}));
}

// A 600 × 600 empty map, corner to corner, default model: the thesis' landscape is exactly zero
// ~700 cells (along the lattice) from the target in double and ~80 in float; with the far field
// it reaches, along the diagonal, in both. (The 2000 × 2000 and 200 × 200 × 72 runs take
// minutes: the ctests reach.far.*, tests/far_reach_check.cmake.)
TEST(Reach, CornerToCornerOfA600x600MapInDoubleAndFloat) {
  const Shape s = Shape::grid2d(600, 600);
  const std::vector<std::uint8_t> free(s.cells(), 0);
  for (const Precision prec : {Precision::Double, Precision::Float}) {
    SCOPED_TRACE(to_string(prec));
    PlanOptions o;
    o.precision = prec;
    const PlanResult r = plan(s, free, {599, 599, 0}, {0, 0, 0}, o);
    ASSERT_TRUE(r.reached) << r.outcome;
    EXPECT_TRUE(r.settled);
    EXPECT_EQ(r.steps, 599);  // the diagonal: optimal
    EXPECT_EQ(r.start_activity, 0.0);  // below the number type's range: the far field carries it
    EXPECT_LT(r.start_log_activity, std::log(1e-300));
    EXPECT_GT(r.start_log_activity, -kInf);
    // Settling over-relaxes the far field's refinements (network_far.cpp kOver): 421 iterations
    // in float, 655 with plain Gauss–Seidel sweeps (a count, not a time: the same on any machine).
    if (prec == Precision::Float) {
      EXPECT_LT(r.iterations, 500);
    }
  }
  PlanOptions o;
  o.model.far_field = false;
  const PlanResult off = plan(s, free, {599, 599, 0}, {0, 0, 0}, o);
  EXPECT_FALSE(off.reached);
  EXPECT_NE(off.outcome.find("the activity underflows in between"), std::string::npos) << off.outcome;
}

// An x, y, θ lattice (26 neighbours, A = 50), corner to corner, in float: the thesis' landscape
// is zero 43 cells out.
TEST(Reach, CornerToCornerOfA60x60x72LatticeInFloat) {
  const Shape s({Axis{60, 1.0, false}, Axis{60, 1.0, false}, Axis{72, 2 * 3.14159265358979 / 72, true}});
  const std::vector<std::uint8_t> free(s.cells(), 0);
  PlanOptions o;
  o.model.A = 50;
  o.precision = Precision::Float;
  const PlanResult r = plan(s, free, {59, 59, 36}, {0, 0, 0}, o);
  ASSERT_TRUE(r.reached) << r.outcome;
  EXPECT_EQ(r.steps, 59);
  EXPECT_EQ(r.start_activity, 0.0);
  o.model.far_field = false;
  const PlanResult off = plan(s, free, {59, 59, 36}, {0, 0, 0}, o);
  EXPECT_FALSE(off.reached);
}

// The robot's own loop (finite steps, the thesis' dynamics, not a settle): a corridor 1500 cells
// long, the target at the far end. The measurement — in a 1000 m world neither robot
// moved a cell in 40 s — was the thesis' landscape underflowing to 0 some hundreds of cells
// out, so the robot never saw a gradient. With the far field the wave reaches it (one cell per
// step, as the thesis' does) and it climbs the whole corridor in double; without, it never moves.
TEST(Reach, ARobotInTheDynamicLoopClimbsA1500CellCorridor) {
  Scene sc;
  sc.shape = Shape::grid2d(1500, 3);
  for (int x = 0; x < 1500; ++x) sc.static_obstacles.push_back({x, 0, 0}), sc.static_obstacles.push_back({x, 2, 0});  // its walls
  sc.robot.start = {0, 1, 0};
  sc.robot.speed = 20;
  SceneTarget t;
  t.id = "far end";
  t.route.points = {{1499, 1, 0}};
  sc.targets.push_back(t);
  sc.dt = 0.05;
  sc.duration = 200;
  const SceneResult on = run_scene(sc);
  ASSERT_TRUE(on.all_caught()) << "ended at t = " << on.end_time << " after " << on.steps << " moves";
  EXPECT_GE(on.steps, 1497);  // caught within a cell of it: the whole corridor
  sc.model.far_field = false;
  sc.duration = 120;  // long enough for the thesis' wave to have crossed the corridor
  const SceneResult off = run_scene(sc);
  EXPECT_FALSE(off.all_caught());
  EXPECT_EQ(off.steps, 0) << "no gradient reaches the robot: it never moves";
}

// Boston_2_256's four longest rows, in float: the paths double takes.
TEST(Reach, BostonsLongestRowsInFloatAsInDouble) {
  const auto m = tools::load_map(std::string(BINN_DATA_DIR) + "/Boston_2_256.map");
  auto rows = tools::load_scen(std::string(BINN_DATA_DIR) + "/Boston_2_256.map.scen");
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.optimal > b.optimal; });
  rows.resize(4);
  const Shape s = Shape::grid2d(m.width, m.height);
  for (const auto& row : rows) {
    SCOPED_TRACE("line " + std::to_string(row.line));
    PlanOptions o;
    const Cell start{row.start_x, row.start_y, 0}, goal{row.goal_x, row.goal_y, 0};
    const PlanResult d = plan(s, m.blocked, start, goal, o);
    o.precision = Precision::Float;
    const PlanResult f = plan(s, m.blocked, start, goal, o);
    ASSERT_TRUE(f.reached) << f.outcome;
    EXPECT_LT(f.length / row.optimal, 1.02);
    EXPECT_NEAR(f.length, d.length, 1e-9);
  }
}

}  // namespace
}  // namespace binn::lattice
