// Holonomic 3-DOF robots (thesis ch. 4): x, y, θ lattices with a rectangular footprint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "binn/lattice/cspace.hpp"
#include "binn/lattice/error.hpp"
#include "binn/lattice/planner.hpp"
#include "binn/lattice/scene.hpp"
#include "geometry_check.hpp"

namespace binn::lattice {
namespace {

const double kPi = std::numbers::pi;

Shape xyt(int w, int h, int bins = 24) { return Shape({Axis{w, 1.0, false}, Axis{h, 1.0, false}, Axis{bins, 2 * kPi / bins, true}}); }

// A 4 × 0.9 body with its base point at the centre, heading +x.
const Polygon kBody = rectangle(-2.0, -0.45, 2.0, 0.45);

struct World {
  std::vector<Polygon> walls;
  void cell(int i, int j) { walls.push_back(cell_square(i, j)); }
  void row(int y, int x0, int x1) { for (int x = x0; x <= x1; ++x) cell(x, y); }
  void col(int x, int y0, int y1) { for (int y = y0; y <= y1; ++y) cell(x, y); }
};

CSpace rasterise(const Shape& s, const World& w) {
  CSpace cs(s, kBody);
  for (const auto& p : w.walls) cs.add(p);
  return cs;
}

// Independent check of the executed path: at every pose the body overlaps no wall (SAT).
void expect_collision_free(const Shape& s, const World& w, const std::vector<Cell>& path) {
  for (const auto& c : path) {
    const Polygon at = placed(kBody, c[0], c[1], 2 * kPi * c[2] / s.size(2));
    for (const auto& wall : w.walls) ASSERT_FALSE(test::overlap(at, wall)) << c[0] << "," << c[1] << "," << c[2];
  }
}

PlanOptions options3d() {
  PlanOptions o;
  o.model.A = 50;  // the thesis' fig. 4.5 value; A = 10 saturates with 26 neighbours
  return o;
}

TEST(Holonomic, ThesisChapter4ParametersSaturateAndAreRefused) {
  PlanOptions o;  // A = 10, μ = 1: gain 1.91 with 26 neighbours
  const Shape s = xyt(10, 10);
  std::vector<std::uint8_t> free(s.cells(), 0);
  EXPECT_THROW(plan(s, free, {1, 1, 0}, {8, 8, 0}, o), ParameterError);
  o.model.mu = 0.5;  // or μ = 0.5 (gain 0.95)
  EXPECT_TRUE(plan(s, free, {1, 1, 0}, {8, 8, 0}, o).reached);
}

// Fig. 4.2: the robot faces into a dead end too narrow to turn in; to face the other way it
// backs out, turns in the open, and comes back in.
TEST(Holonomic, Fig4_2_TurnsAroundOutsideADeadEnd) {
  const Shape s = xyt(20, 20);
  World w;
  w.row(8, 1, 12);
  w.row(12, 1, 12);
  w.col(1, 9, 11);
  const CSpace cs = rasterise(s, w);
  const Cell start{5, 10, 12}, goal{5, 10, 0};  // facing the closed end → facing out
  ASSERT_FALSE(cs.blocked(start));
  ASSERT_FALSE(cs.blocked(goal));
  // No room to turn inside: across the corridor (bins 6 and 18, ±90°) is forbidden everywhere in it.
  for (int x = 2; x <= 10; ++x)
    for (int y = 9; y <= 11; ++y) {
      EXPECT_TRUE(cs.blocked({x, y, 6})) << x << "," << y;
      EXPECT_TRUE(cs.blocked({x, y, 18})) << x << "," << y;
    }
  const PlanResult r = plan(s, cs.blocked(), start, goal, options3d());
  ASSERT_TRUE(r.reached) << r.outcome;
  expect_collision_free(s, w, r.path);
  int max_x = 0;
  for (const auto& c : r.path) max_x = std::max(max_x, c[0]);
  EXPECT_GE(max_x, 13) << "it must leave the corridor (x <= 12) to turn";
  // It turns through ±90° only outside the corridor.
  for (const auto& c : r.path)
    if (c[2] == 6 || c[2] == 18) {
      EXPECT_GE(c[0], 11) << c[0] << "," << c[1] << "," << c[2];
    }
}

// Fig. 4.3: a house with a central door C and a far door: with C open the robot takes the
// short route, with C closed the long one; no deadlock in the rooms' dead ends.
TEST(Holonomic, Fig4_3_HouseDoorOpenShortRouteClosedLongRoute) {
  const Shape s = xyt(30, 30);
  auto house = [](bool door_c_open) {
    World w;
    for (int y = 0; y <= 29; ++y)
      if (!(y >= 13 && y <= 17 && door_c_open) && !(y >= 23 && y <= 27)) w.cell(15, y);  // wall with doors C and far
    w.row(8, 4, 11);   // a room's dead end on the left
    w.col(11, 9, 12);
    w.row(8, 19, 26);  // and one on the right
    return w;
  };
  const Cell start{6, 4, 0}, goal{24, 4, 0};
  const World open = house(true), closed = house(false);
  const PlanResult a = plan(s, rasterise(s, open).blocked(), start, goal, options3d());
  const PlanResult b = plan(s, rasterise(s, closed).blocked(), start, goal, options3d());
  ASSERT_TRUE(a.reached) << a.outcome;
  ASSERT_TRUE(b.reached) << b.outcome;
  expect_collision_free(s, open, a.path);
  expect_collision_free(s, closed, b.path);
  int amax = 0, bmax = 0;
  for (const auto& c : a.path) amax = std::max(amax, c[1]);
  for (const auto& c : b.path) bmax = std::max(bmax, c[1]);
  EXPECT_LE(amax, 18) << "through door C";
  EXPECT_GE(bmax, 22) << "round through the far door";
  EXPECT_GT(b.length, a.length + 10);
}

// Issue 21: an obstacle that appears across the robot's way changes its next move within one
// tick (0.05 s in binn-robot's five sub-steps of 0.01 s) when it closes the next
// configuration, and the move is the one the settled landscape gives (what a replan from
// scratch would decide, bench/BM_CycleAgainstReplan) within three ticks when the wall stands
// a few cells ahead: the change spreads one cell per sub-step (docs/performance.md). Without
// the wall the settled move stays as it was over the same ticks, so each change is the wall's.
TEST(Holonomic, ASuddenWallAcrossTheWayChangesTheNextMoveWithinTicks) {
  const Shape s = xyt(40, 24);
  const Polygon body = rectangle(-1.0, -0.4, 1.0, 0.4);
  const Cell robot{8, 12, 0}, goal{34, 12, 0};
  struct Run {
    std::unique_ptr<CSpace> cs;
    std::unique_ptr<DynamicPlanner> planner;
  };
  auto settled = [&] {
    Run r{std::make_unique<CSpace>(s, body), std::make_unique<DynamicPlanner>(s, options3d().model)};
    r.planner->set_blocked(r.cs->blocked());
    r.planner->set_targets(std::span<const Cell>(&goal, 1));
    for (int i = 0; i < 400; ++i) r.planner->network().step(kSteadyStep);
    r.cs->take_changes();
    return r;
  };
  const Cell ahead{9, 12, 0};
  {
    Run quiet = settled();
    ASSERT_EQ(quiet.planner->next_move(robot).to, ahead) << "straight on towards the goal";
    for (int tick = 1; tick <= 3; ++tick) {
      quiet.planner->integrate(0.05, 0.01);
      EXPECT_EQ(quiet.planner->next_move(robot).to, ahead) << "no wall, tick " << tick;
    }
  }
  // (a) The wall closes the next configuration: the move changes in the first tick (the robot
  // stops; it turns in the ticks after). (b) Within four ticks the move is the settled
  // landscape's, a replan's decision (measured: tick 4 for the wall at x0 = 10, tick 3 at 13).
  for (const double x0 : {10.0, 13.0}) {
    Run fresh = settled();
    fresh.cs->add(rectangle(x0, 9, x0 + 1, 15));  // a wall 6 cells long across the way, open at both ends
    fresh.planner->apply_changes(fresh.cs->take_changes(), fresh.cs->blocked());
    for (int i = 0; i < 400; ++i) fresh.planner->network().step(kSteadyStep);
    const Move replan = fresh.planner->next_move(robot);
    ASSERT_FALSE(replan.stay());
    EXPECT_NE(replan.to, ahead) << "x0 " << x0 << ": the wall changes the settled decision";

    Run run = settled();
    run.cs->add(rectangle(x0, 9, x0 + 1, 15));
    run.planner->apply_changes(run.cs->take_changes(), run.cs->blocked());
    Move m;
    int agreed = 0;  // the first tick whose move is the replan's
    for (int tick = 1; tick <= 4; ++tick) {
      run.planner->integrate(0.05, 0.01);
      m = run.planner->next_move(robot);
      if (tick == 1 && x0 == 10.0) {
        ASSERT_TRUE(run.planner->network().blocked(ahead)) << "the wall closes the next configuration";
        EXPECT_NE(m.to, ahead) << "the next move changed within one tick";
      }
      if (!agreed && m.to == replan.to) agreed = tick;
    }
    EXPECT_EQ(m.to, replan.to) << "x0 " << x0 << ": the settled decision after four ticks";
    EXPECT_GE(agreed, 1) << "x0 " << x0;
    std::printf("wall at x0 = %.0f: the replan's move from tick %d\n", x0, agreed);
  }
}

}  // namespace
}  // namespace binn::lattice
