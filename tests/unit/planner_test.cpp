#include "binn/lattice/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "binn/lattice/dijkstra.hpp"
#include "binn/lattice/error.hpp"
#include "binn/lattice/scene.hpp"
#include "movingai.hpp"
#include "test_maps.hpp"

namespace binn::lattice {
namespace {

void expect_collision_free(const test::Grid& g, const PlanResult& r) {
  for (const auto& c : r.path) EXPECT_FALSE(g.at(c[0], c[1])) << "path enters obstacle (" << c[0] << "," << c[1] << ")";
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const int dx = r.path[i][0] - r.path[i - 1][0], dy = r.path[i][1] - r.path[i - 1][1];
    EXPECT_LE(std::abs(dx) + std::abs(dy), 2);
    if (dx != 0 && dy != 0) {  // no corner cutting
      EXPECT_FALSE(g.at(r.path[i - 1][0] + dx, r.path[i - 1][1]));
      EXPECT_FALSE(g.at(r.path[i - 1][0], r.path[i - 1][1] + dy));
    }
  }
}

// Fig. 2.1: the robot starts inside the concave U, the target is behind its bottom.
// A potential field stalls at the bottom; the landscape leads out and around.
TEST(Planner, EscapesTheUShapedTrap) {
  const auto g = test::u_trap();
  const Shape s = Shape::grid2d(g.w, g.h);
  const PlanResult r = plan(s, g.blocked, {15, 17, 0}, {15, 27, 0}, PlanOptions{});
  ASSERT_TRUE(r.reached) << r.outcome;
  expect_collision_free(g, r);
  const auto best = dijkstra(s, g.blocked, {15, 17, 0}, {15, 27, 0});
  // Leaves by the opening, nearly the shortest way round: measured 37.21 vs 35.56 (the
  // landscape's metric weighs a diagonal 1.15x a straight step, not √2: docs/numerics.md).
  EXPECT_LT(r.length / best.length, 1.05);
  int min_y = 30;
  for (const auto& c : r.path) min_y = std::min(min_y, c[1]);
  EXPECT_LE(min_y, 9);  // it really went out through the top of the U
}

// Fig. 2.2: a 17x17 maze is solved by the globally shortest (here: the only) path.
TEST(Planner, SolvesThe17x17MazeOptimally) {
  const auto g = test::maze17();
  const Shape s = Shape::grid2d(g.w, g.h);
  const PlanResult r = plan(s, g.blocked, {1, 1, 0}, {9, 9, 0}, PlanOptions{});
  ASSERT_TRUE(r.reached) << r.outcome;
  expect_collision_free(g, r);
  const auto best = dijkstra(s, g.blocked, {1, 1, 0}, {9, 9, 0});
  EXPECT_EQ(r.path, best.path);
  EXPECT_GT(r.steps, 16);  // a real maze, not a straight corridor
}

// Seeded random 32x32 maps, 20 % obstacles, 8 queries each: every connected query is
// reached and the length ratio to Dijkstra over the same move graph stays bounded.
// Measured (80 queries): median 1.02, max 1.26.
TEST(Planner, RandomMapsStayCloseToDijkstra) {
  int queries = 0;
  double worst = 1.0;
  test::for_random_queries(77, [&](const test::Grid& g, unsigned seed, int q, const Cell& a, const Cell& b) {
    const Shape s = Shape::grid2d(g.w, g.h);
    const auto best = dijkstra(s, g.blocked, a, b);
    const PlanResult r = plan(s, g.blocked, a, b, PlanOptions{});
    EXPECT_EQ(r.reached, best.found) << "seed " << seed << " query " << q << ": " << r.outcome;
    if (!best.found) {
      EXPECT_EQ(r.steps, 0);  // no landscape reaches it: the robot stays, it does not wander
      return;
    }
    expect_collision_free(g, r);
    ++queries;
    worst = std::max(worst, r.length / best.length);
    EXPECT_GE(r.length, best.length - 1e-9);
  });
  EXPECT_GT(queries, 60);
  EXPECT_LT(worst, 1.30);
}

TEST(Planner, SamePathForSameInputAndAnyThreadCount) {
  const auto m = tools::load_map(std::string(BINN_DATA_DIR) + "/arena.map");
  const Shape s = Shape::grid2d(m.width, m.height);
  PlanOptions o;
  const PlanResult a = plan(s, m.blocked, {1, 3, 0}, {40, 40, 0}, o);
  o.threads = 2;
  const PlanResult b = plan(s, m.blocked, {1, 3, 0}, {40, 40, 0}, o);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.iterations, b.iterations);
  // Golden values of this query (arena.map is the MovingAI 'dao' arena).
  EXPECT_EQ(a.steps, 42);
  EXPECT_NEAR(a.length, 56.0833, 1e-4);
  EXPECT_EQ(a.path[1], (Cell{2, 4, 0}));
}

// Reach: the longest row of Boston_2_256.map.scen (343.3 cells). Double reaches it; so does
// float, through its far field (ModelParams::far_field). Without it — the thesis' landscape as
// float holds it — float's landscape underflows to exactly zero long before (docs/numerics.md).
TEST(Planner, ReachesTheFarCornerOfBostonInDoubleAndInFloatButNotInFloatWithoutTheFarField) {
  const auto m = tools::load_map(std::string(BINN_DATA_DIR) + "/Boston_2_256.map");
  const Shape s = Shape::grid2d(m.width, m.height);
  PlanOptions o;
  const PlanResult r = plan(s, m.blocked, {254, 4, 0}, {74, 247, 0}, o);
  ASSERT_TRUE(r.reached) << r.outcome;
  EXPECT_TRUE(r.settled);
  EXPECT_LT(r.length / 343.33304443, 1.01);
  o.precision = Precision::Float;
  const PlanResult far = plan(s, m.blocked, {254, 4, 0}, {74, 247, 0}, o);
  ASSERT_TRUE(far.reached) << far.outcome;
  EXPECT_TRUE(far.settled);
  EXPECT_EQ(far.path, r.path);
  o.model.far_field = false;
  const PlanResult f = plan(s, m.blocked, {254, 4, 0}, {74, 247, 0}, o);
  EXPECT_FALSE(f.reached);
  EXPECT_NE(f.outcome.find("activity is zero: the landscape reaches "), std::string::npos) << f.outcome;
  EXPECT_NE(f.outcome.find("(in float: --precision double reaches further)"), std::string::npos) << f.outcome;
  // The reach it names is short of the start's distance, which it names too.
  double reach = 0, here = 0;
  ASSERT_EQ(std::sscanf(f.outcome.c_str() + f.outcome.find("reaches "), "reaches %lf cells from the target along the lattice, and this cell is %lf",
                        &reach, &here), 2) << f.outcome;
  EXPECT_GT(reach, 50.0);
  EXPECT_LT(reach, here);
}

// A start walled off from the goal: the outcome says there is no way, not that activity decayed.
TEST(Planner, AStartWithNoWayToTheGoalSaysSo) {
  test::Grid g{12, 12, std::vector<std::uint8_t>(144, 0)};
  for (int i = 0; i < 5; ++i) g.set(i, 4), g.set(4, i);
  const PlanResult r = plan(Shape::grid2d(12, 12), g.blocked, {1, 1, 0}, {10, 10, 0}, PlanOptions{});
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.outcome.find("no way along the lattice connects it with the target"), std::string::npos) << r.outcome;
}

TEST(Planner, RejectsBlockedOrOutsideStartAndGoal) {
  const auto g = test::u_trap();
  const Shape s = Shape::grid2d(g.w, g.h);
  try {
    plan(s, g.blocked, {8, 12, 0}, {1, 1, 0}, PlanOptions{});
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "start (8,12) is blocked");
  }
  try {
    plan(s, g.blocked, {1, 1, 0}, {30, 1, 0}, PlanOptions{});
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "goal (30,1) is outside the 30x30 lattice");
  }
  PlanOptions bad;
  bad.tolerance = 0;
  EXPECT_THROW(plan(s, g.blocked, {1, 1, 0}, {2, 2, 0}, bad), ParameterError);
}

// The distance transform behind a plan's clearance equals clearance() cell by cell: random
// 2-D maps, an x, y, θ lattice whose θ axis wraps, and a map without obstacles; on two and
// three threads (each axis' lines shared out) the same values exactly.
TEST(Planner, ClearancesAreTheDistanceToTheNearestObstacleEverywhere) {
  std::mt19937 rng(7);
  for (const Shape& shape : {Shape::grid2d(31, 17), Shape({Axis{9, 1.0, false}, Axis{7, 1.0, false}, Axis{12, 0.5, true}})}) {
    for (const double density : {0.0, 0.02, 0.2}) {
      std::vector<std::uint8_t> blocked(shape.cells(), 0);
      std::bernoulli_distribution b(density);
      for (auto& x : blocked) x = b(rng) ? 1 : 0;
      const auto all = clearances(shape, blocked);
      EXPECT_EQ(clearances(shape, blocked, 2), all) << shape.describe() << " density " << density;
      EXPECT_EQ(clearances(shape, blocked, 3), all) << shape.describe() << " density " << density;
      const Indexer ix(shape);
      for (std::size_t i = 0; i < blocked.size(); ++i) {
        const double want = clearance(shape, blocked, ix.cell(static_cast<std::int64_t>(i)));
        if (std::isinf(want)) EXPECT_TRUE(std::isinf(all[i])) << shape.describe() << " cell " << i;
        else EXPECT_NEAR(all[i], want, 1e-9) << shape.describe() << " density " << density << " cell " << i;
      }
    }
  }
}

TEST(Planner, PrecisionNamesRoundTrip) {
  for (Precision p : {Precision::Float, Precision::Double}) EXPECT_EQ(precision_from_string(to_string(p)), p);
  EXPECT_THROW(precision_from_string("half"), ParameterError);
}

}  // namespace
}  // namespace binn::lattice
