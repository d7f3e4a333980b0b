// The settle's presolve (binn/lattice/presolve.hpp, issue 21 target 1): the same fixed point of
// eq. (2.7) as Jacobi from rest, the same paths, in a dozen sweeps instead of hundreds of steps.
#include "binn/lattice/presolve.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <omp.h>

#include "binn/lattice/network.hpp"
#include "binn/lattice/planner.hpp"
#include "movingai.hpp"
#include "test_maps.hpp"

namespace binn::lattice {
namespace {

struct Settled {
  std::vector<double> activity;
  int iterations{0};
};

// Jacobi iterations of eq. (2.7) at rest until no neuron changes by more than 1e-6 of itself
// (plan()'s rule, its default tolerance), from rest or from `start`.
Settled settle(const Shape& s, std::span<const std::uint8_t> blocked, const Cell& goal, const std::vector<double>& start = {}) {
  Network<double> net(s, ModelParams{});
  net.set_obstacles(blocked);
  net.set_target(goal, true);
  if (!start.empty()) net.set_activity(start);
  Settled r;
  do ++r.iterations;
  while (net.step(kSteadyStep, 1e-6) != 0 && r.iterations < 10000);
  r.activity = net.activity();
  return r;
}

// The largest |a − b| / |b| over the cells; a cell zero in one and not the other counts as 1.
double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (b[i] == 0.0 || a[i] == 0.0) {
      if (a[i] != b[i]) worst = 1.0;
      continue;
    }
    worst = std::max(worst, std::abs(a[i] - b[i]) / std::abs(b[i]));
  }
  return worst;
}

// One query planned with the presolve (the default) and without it (Jacobi from rest).
struct BothPlans {
  PlanResult with, without;
};
BothPlans plan_both(const Shape& s, std::span<const std::uint8_t> blocked, const Cell& a, const Cell& b) {
  PlanOptions without;
  without.presolve = false;
  return {plan(s, blocked, a, b, PlanOptions{}), plan(s, blocked, a, b, without)};
}

// Boston_2_256's longest row, (254,4) -> (74,247): Jacobi from rest needs 617 iterations (the
// map is that deep); the presolve reaches the same landscape in about a dozen sweeps, after which
// one Jacobi iteration finds nothing left to change. Both are within their stopping rules'
// error of the fixed point, so they agree to a few times 1e-6.
TEST(Presolve, BostonSettlesToJacobisLandscapeInAFewSweeps) {
  const auto m = tools::load_map(std::string(BINN_DATA_DIR) + "/Boston_2_256.map");
  const Shape s = Shape::grid2d(m.width, m.height);
  const Cell goal{74, 247, 0};
  const Settled jacobi = settle(s, m.blocked, goal);
  EXPECT_GT(jacobi.iterations, 500);
  const Cell targets[] = {goal};
  // As plan() runs it: to a quarter of the tolerance.
  const PresolveResult pre = presolve_steady(s, m.blocked, targets, ModelParams{}, Neighbourhood(s, NeighbourhoodSpec{}), 2.5e-7);
  ASSERT_TRUE(pre.used) << pre.why_not;
  EXPECT_LE(pre.sweeps, 16);  // measured 12
  EXPECT_LE(pre.max_change, 2.5e-7);
  const Settled confirmed = settle(s, m.blocked, goal, pre.activity);
  EXPECT_EQ(confirmed.iterations, 1);  // no neuron changes by more than 1e-6 of itself
  EXPECT_LT(max_relative_difference(pre.activity, confirmed.activity), 1e-6);
  EXPECT_LT(max_relative_difference(confirmed.activity, jacobi.activity), 1e-5);
  // The far corner holds about 1e-163: the relative agreement holds there too.
  const std::size_t far = static_cast<std::size_t>(4 * m.width + 254);
  EXPECT_GT(jacobi.activity[far], 0.0);
  EXPECT_LT(jacobi.activity[far], 1e-150);
  EXPECT_NEAR(confirmed.activity[far] / jacobi.activity[far], 1.0, 1e-5);
}

// The presolve on two threads (a plan with threads >= 2 and a free core; fixed: always) and the
// Jacobi iterations after it are bit for bit the same for any thread count, so a plan with two
// threads is the one-thread plan exactly.
TEST(Presolve, APlanIsTheSameBitForBitWithTwoThreads) {
  const auto m = tools::load_map(std::string(BINN_DATA_DIR) + "/Boston_2_256.map");
  const Shape s = Shape::grid2d(m.width, m.height);
  PlanOptions one, two;
  two.threads = 2;
  two.thread_policy = NetworkThreadPolicy::Fixed;
  const PlanResult a = plan(s, m.blocked, {254, 4, 0}, {74, 247, 0}, one), b = plan(s, m.blocked, {254, 4, 0}, {74, 247, 0}, two);
  EXPECT_GT(a.presolve_sweeps, 0);
  EXPECT_EQ(a.presolve_sweeps, b.presolve_sweeps);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.start_activity, b.start_activity);  // exactly
  EXPECT_EQ(a.path, b.path);
}

// The presolve on two threads against one, result by result: the landscape bit for bit, the
// sweeps, the last change, the progress calls (in order, from either thread). Boston's 12th sweep
// is the last, so the 13th, begun beside it, is undone every time; the small maps finish their
// order before the sweeps begin; a tolerance of 0 runs to the cap of 200 sweeps; min_activity
// above the landscape stops the label-setting pass on both threads. Each is run several times:
// a race would show as a difference now and then.
TEST(Presolve, TwoThreadsGiveTheOneThreadResultBitForBit) {
  struct Case {
    std::string map;
    Cell goal;
    double tolerance, min_activity;
  };
  const std::vector<Case> cases = {{"Boston_2_256.map", {74, 247, 0}, 2.5e-7, 1e-250},
                                   {"Boston_2_256.map", {254, 4, 0}, 2.5e-7, 1e-250},
                                   {"arena.map", {10, 10, 0}, 2.5e-7, 1e-250},
                                   {"maze-32-32-2.map", {1, 1, 0}, 2.5e-7, 1e-250},
                                   {"room-32-32-4.map", {30, 2, 0}, 2.5e-7, 1e-250},
                                   {"random-32-32-20.map", {16, 16, 0}, 0.0, 1e-250},
                                   {"Boston_2_256.map", {74, 247, 0}, 2.5e-7, 1e-30}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.map + " goal " + std::to_string(c.goal[0]) + "," + std::to_string(c.goal[1]));
    const auto m = tools::load_map(std::string(BINN_DATA_DIR) + "/" + c.map);
    const Shape s = Shape::grid2d(m.width, m.height);
    ASSERT_FALSE(m.blocked[static_cast<std::size_t>(c.goal[1] * m.width + c.goal[0])]);
    const Neighbourhood nb(s, NeighbourhoodSpec{});
    const Cell targets[] = {c.goal};
    std::vector<std::pair<int, double>> calls_one;
    const auto one = presolve_steady(s, m.blocked, targets, ModelParams{}, nb, c.tolerance, c.min_activity,
                                     [&](int k, double ch) { calls_one.emplace_back(k, ch); }, 1);
    if (c.min_activity > 1e-100) {
      EXPECT_FALSE(one.used);
      EXPECT_NE(one.why_not.find("below min_activity"), std::string::npos) << one.why_not;
    } else {
      ASSERT_TRUE(one.used) << one.why_not;
      EXPECT_EQ(one.sweeps, c.tolerance == 0.0 ? 200 : static_cast<int>(calls_one.size()));
    }
    for (int run = 0; run < (c.map == "Boston_2_256.map" ? 4 : 20); ++run) {
      std::vector<std::pair<int, double>> calls_two;
      const auto two = presolve_steady(s, m.blocked, targets, ModelParams{}, nb, c.tolerance, c.min_activity,
                                       [&](int k, double ch) { calls_two.emplace_back(k, ch); }, 2);
      ASSERT_EQ(two.used, one.used) << "run " << run;
      EXPECT_EQ(two.why_not, one.why_not);
      EXPECT_EQ(two.sweeps, one.sweeps) << "run " << run;
      EXPECT_EQ(two.max_change, one.max_change) << "run " << run;  // exactly
      EXPECT_EQ(calls_two, calls_one) << "run " << run;
      ASSERT_EQ(two.activity.size(), one.activity.size());
      std::size_t differ = 0;
      for (std::size_t i = 0; i < one.activity.size(); ++i) differ += two.activity[i] != one.activity[i] ? 1 : 0;
      ASSERT_EQ(differ, 0u) << "run " << run << ": cells that differ";
    }
  }
}

// Called inside a parallel region (nested: one thread for the presolve's own region), threads = 2
// runs its stages in turn on the one thread it gets: the same result.
TEST(Presolve, TwoThreadsAskedForInsideAParallelRegionGiveTheSameResult) {
  const auto m = tools::load_map(std::string(BINN_DATA_DIR) + "/arena.map");
  const Shape s = Shape::grid2d(m.width, m.height);
  const Cell targets[] = {{10, 10, 0}};
  const Neighbourhood nb(s, NeighbourhoodSpec{});
  const auto one = presolve_steady(s, m.blocked, targets, ModelParams{}, nb, 2.5e-7, 1e-250, {}, 1);
  ASSERT_TRUE(one.used);
  std::vector<PresolveResult> inner(2);
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);  // the presolve's region is nested: one thread
#pragma omp parallel num_threads(2)
  inner[static_cast<std::size_t>(omp_get_thread_num())] = presolve_steady(s, m.blocked, targets, ModelParams{}, nb, 2.5e-7, 1e-250, {}, 2);
  omp_set_max_active_levels(levels);
  for (const auto& r : inner) {
    EXPECT_EQ(r.sweeps, one.sweeps);
    EXPECT_EQ(r.max_change, one.max_change);
    EXPECT_TRUE(r.activity == one.activity);
  }
}

// An exception from the progress callback leaves presolve_steady() as on one thread (on two,
// once both threads are done: not through the parallel region, which would end the program).
TEST(Presolve, AnExceptionFromTheProgressCallbackReachesTheCaller) {
  const auto m = tools::load_map(std::string(BINN_DATA_DIR) + "/arena.map");
  const Shape s = Shape::grid2d(m.width, m.height);
  const Cell targets[] = {{10, 10, 0}};
  const Neighbourhood nb(s, NeighbourhoodSpec{});
  for (const int threads : {1, 2}) {
    int calls = 0;
    const auto stop_at_3 = [&](int sweep, double) {
      ++calls;
      if (sweep == 3) throw std::runtime_error("stop at sweep 3");
    };
    EXPECT_THROW(presolve_steady(s, m.blocked, targets, ModelParams{}, nb, 2.5e-7, 1e-250, stop_at_3, threads), std::runtime_error)
        << threads << " thread(s)";
    EXPECT_GE(calls, 3);
  }
}

// The presolve keeps its arrays per thread between calls: a call after one that stopped early
// (below min_activity: buckets left full) and a smaller map after a larger one give what a
// fresh thread's first call gives, bit for bit.
TEST(Presolve, KeptArraysChangeNoLaterResult) {
  const auto boston = tools::load_map(std::string(BINN_DATA_DIR) + "/Boston_2_256.map");
  const auto maze = tools::load_map(std::string(BINN_DATA_DIR) + "/maze-32-32-2.map");
  const Shape sb = Shape::grid2d(boston.width, boston.height), sm = Shape::grid2d(maze.width, maze.height);
  const Cell tb[] = {{74, 247, 0}}, tm[] = {{1, 1, 0}};
  const auto run = [&](bool big, double min_activity, int threads) {
    return presolve_steady(big ? sb : sm, big ? boston.blocked : maze.blocked, big ? tb : tm, ModelParams{},
                           Neighbourhood(big ? sb : sm, NeighbourhoodSpec{}), 2.5e-7, min_activity, {}, threads);
  };
  PresolveResult fresh_big, fresh_small;
  std::thread([&] { fresh_big = run(true, 1e-250, 1); }).join();
  std::thread([&] { fresh_small = run(false, 1e-250, 1); }).join();
  ASSERT_TRUE(fresh_big.used && fresh_small.used);
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " thread(s)");
    EXPECT_FALSE(run(true, 1e-30, threads).used);  // stops early
    const auto big = run(true, 1e-250, threads);
    EXPECT_EQ(big.sweeps, fresh_big.sweeps);
    EXPECT_TRUE(big.activity == fresh_big.activity);
    const auto small = run(false, 1e-250, threads);
    EXPECT_EQ(small.sweeps, fresh_small.sweeps);
    EXPECT_TRUE(small.activity == fresh_small.activity);
  }
}

// plan() with the presolve (the default) and without it (Jacobi from rest, the thesis' settle)
// take the same path on every tenth row of Boston_2_256.map.scen (86 queries, every distance).
TEST(Presolve, BostonPlansTakeTheSamePathsWithAndWithoutIt) {
  const auto m = tools::load_map(std::string(BINN_DATA_DIR) + "/Boston_2_256.map");
  const auto rows = tools::load_scen(std::string(BINN_DATA_DIR) + "/Boston_2_256.map.scen");
  const Shape s = Shape::grid2d(m.width, m.height);
  int compared = 0;
  for (std::size_t i = 0; i < rows.size(); i += 10) {
    const auto& row = rows[i];
    SCOPED_TRACE("scen line " + std::to_string(row.line));
    const auto [p, q] = plan_both(s, m.blocked, {row.start_x, row.start_y, 0}, {row.goal_x, row.goal_y, 0});
    EXPECT_GT(p.presolve_sweeps, 0);
    EXPECT_EQ(q.presolve_sweeps, 0);
    EXPECT_LE(p.iterations, 2);
    EXPECT_TRUE(p.reached) << p.outcome;
    EXPECT_EQ(p.path, q.path);
    ++compared;
  }
  EXPECT_GT(compared, 80);
}

// Every row of the shipped 32 × 32 and arena .scen files (1,704 queries): the same paths with and
// without the presolve. maze-32-32-2's row 56 has two neighbours within the tolerance of each
// other on its way; the presolve stopped at four times the tolerance took the other one there.
TEST(Presolve, EveryShippedSmallScenarioRowTakesTheSamePathWithAndWithoutIt) {
  int compared = 0;
  for (const char* file : {"arena.map.scen", "maze-32-32-2-random-1.scen", "random-32-32-10-random-1.scen",
                           "random-32-32-20-random-1.scen", "room-32-32-4-random-1.scen"}) {
    const auto rows = tools::load_scen(std::string(BINN_DATA_DIR) + "/" + file);
    const auto m = tools::load_map(std::string(BINN_DATA_DIR) + "/" + std::filesystem::path(rows.at(0).map).filename().string());
    const Shape s = Shape::grid2d(m.width, m.height);
    for (const auto& row : rows) {
      const auto [p, q] = plan_both(s, m.blocked, {row.start_x, row.start_y, 0}, {row.goal_x, row.goal_y, 0});
      EXPECT_EQ(p.path, q.path) << file << " line " << row.line;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 1704);
}

// Seeded random 32x32 maps (20 % obstacles) and 8 queries each: the same paths and outcomes
// with and without the presolve, unreachable starts and walled-in goals included.
TEST(Presolve, RandomMapsTakeTheSamePathsWithAndWithoutIt) {
  int unreached = 0;
  test::for_random_queries(31, [&](const test::Grid& g, unsigned seed, int k, const Cell& a, const Cell& b) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " query " + std::to_string(k));
    const Shape s = Shape::grid2d(g.w, g.h);
    const auto [p, q] = plan_both(s, g.blocked, a, b);
    EXPECT_GT(p.presolve_sweeps, 0);
    EXPECT_EQ(p.path, q.path);
    EXPECT_EQ(p.reached, q.reached);
    EXPECT_EQ(p.outcome, q.outcome);
    unreached += p.reached ? 0 : 1;
  });
  EXPECT_GT(unreached, 0);  // the walled-off cases were compared too
}

// Where the network does not qualify, presolve_steady() says why and computes nothing, and
// plan() settles by Jacobi from rest as before.
TEST(Presolve, SaysWhyWhereItDoesNotApply) {
  const Shape flat = Shape::grid2d(8, 8);
  const std::vector<std::uint8_t> free(flat.cells(), 0);
  const Cell targets[] = {{4, 4, 0}};
  ModelParams additive;
  additive.model = Model::Additive;
  const auto a = presolve_steady(flat, free, targets, additive, Neighbourhood(flat, NeighbourhoodSpec{}), 1e-6);
  EXPECT_FALSE(a.used);
  EXPECT_EQ(a.why_not, "model additive (only shunting)");
  EXPECT_TRUE(a.activity.empty());
  const Shape cube({Axis{8, 1.0, false}, Axis{8, 1.0, false}, Axis{4, 1.0, false}});
  const std::vector<std::uint8_t> free3(cube.cells(), 0);
  const auto c = presolve_steady(cube, free3, targets, ModelParams{}, Neighbourhood(cube, NeighbourhoodSpec{}), 1e-6);
  EXPECT_FALSE(c.used);
  EXPECT_EQ(c.why_not, "not a 2-D lattice");
  ModelParams strong;  // B²·Σw ≥ D·E: an obstacle could turn positive, and the presolve drops it
  strong.E = 1;
  const auto e = presolve_steady(flat, free, targets, strong, Neighbourhood(flat, NeighbourhoodSpec{}), 1e-6);
  EXPECT_FALSE(e.used);
  EXPECT_NE(e.why_not.find("D·E"), std::string::npos) << e.why_not;
  PlanOptions o;
  o.precision = Precision::Float;  // float: the far field's range, not the presolve's
  const PlanResult f = plan(flat, free, {0, 0, 0}, {7, 7, 0}, o);
  EXPECT_TRUE(f.reached);
  EXPECT_EQ(f.presolve_sweeps, 0);
}

}  // namespace
}  // namespace binn::lattice
