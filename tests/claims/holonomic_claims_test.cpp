// Holonomic 3-DOF robots in changing scenes (thesis ch. 4.3.2–4.3.3, figs. 4.4 and 4.5) on the
// engine's scene driver. A = 50 (the thesis' fig. 4.5 value): the thesis' A = 10 saturates
// with 26 neighbours (docs/models.md, "Gain").
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../unit/geometry_check.hpp"
#include "binn/lattice/cspace.hpp"
#include "binn/lattice/scene.hpp"

namespace binn::lattice {
namespace {

const double kPi = std::numbers::pi;
Shape xyt(int w, int h) { return Shape({Axis{w, 1.0, false}, Axis{h, 1.0, false}, Axis{24, 2 * kPi / 24, true}}); }

// Fig. 4.4: 30×20×24, (2,5,0) → (27,17,12). Without obstacles the robot passes (11,14,15) —
// the very configuration at which the thesis drops a V of obstacles in front of it; binn drops
// it there too. The robot backs away from the target, goes around the V and arrives.
TEST(HolonomicClaims, Fig4_4_SuddenVShapedObstacles) {
  const Shape s = xyt(30, 20);
  const Polygon body = rectangle(-1.0, -0.4, 1.0, 0.4);
  Scene sc;
  sc.shape = s;
  sc.model.A = 50;
  SceneTarget t;
  t.id = "goal";
  t.route.points = {{27, 17, 12}};
  sc.targets = {t};
  sc.catch_distance = 0;
  sc.robot.start = {2, 5, 0};
  sc.robot.speed = 20;
  sc.duration = 20;
  const SceneResult free_run = run_scene(sc);
  ASSERT_TRUE(free_run.all_caught());
  bool passes = false;
  for (const auto& p : free_run.robot) passes = passes || p.cell == Cell{11, 14, 15};
  ASSERT_TRUE(passes) << "the free run no longer passes (11,14,15)";

  std::vector<Polygon> v;
  for (int i = 0; i <= 4; ++i) {  // apex (18,16), open toward the robot
    v.push_back(cell_square(18 - i, 16 + i));
    v.push_back(cell_square(18 - i, 16 - i));
  }
  CSpace cs(s, body);
  for (const auto& p : v) cs.add(p);
  SceneEvent ev;
  ev.on_enter = true;
  ev.region_lo = ev.region_hi = {11, 14, 15};
  ev.add_obstacles = blocked_cells(s, cs.blocked());
  sc.events = {ev};
  const SceneResult r = run_scene(sc);
  ASSERT_TRUE(std::isfinite(r.event_time[0]));
  ASSERT_TRUE(r.all_caught());
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.length, free_run.length);
  bool backed_away = false;
  for (std::size_t i = 1; i < r.robot.size(); ++i) {
    if (r.robot[i].t < r.event_time[0]) continue;
    const auto d = [](const Cell& c) { return std::hypot(27 - c[0], 17 - c[1]); };
    backed_away = backed_away || d(r.robot[i].cell) > d(r.robot[i - 1].cell) + 0.5;
    const Polygon at = placed(body, r.robot[i].cell[0], r.robot[i].cell[1], 2 * kPi * r.robot[i].cell[2] / 24);
    for (const auto& w : v) ASSERT_FALSE(test::overlap(at, w)) << i;
  }
  EXPECT_TRUE(backed_away);
}

// Fig. 4.5: two moving targets; the goal is either one. Target 2 starts closer and runs away
// along x at 50; target 1 comes toward the robot at 30. At 100 the robot catches target 2; at
// 50 it first heads for target 2, then catches target 1.
TEST(HolonomicClaims, Fig4_5_RobotSpeedDecidesWhichMovingTargetIsCaught) {
  auto scene = [](double v) {
    Scene sc;
    sc.shape = xyt(30, 30);
    sc.model.A = 50;
    SceneTarget t1, t2;
    t1.id = "target1";
    t1.route.points = {{28, 2, 4}, {2, 10, 4}};
    t1.route.speed = 30;
    t2.id = "target2";
    t2.route.points = {{7, 7, 6}, {29, 7, 6}};
    t2.route.speed = 50;
    sc.targets = {t1, t2};
    sc.goal = Scene::Goal::Closest;
    sc.robot.start = {1, 1, 0};
    sc.robot.speed = v;
    sc.duration = 5;
    return sc;
  };
  const SceneResult fast = run_scene(scene(100)), slow = run_scene(scene(50));
  EXPECT_LT(fast.caught[0], 0);
  EXPECT_GE(fast.caught[1], 0) << "the fast robot catches target 2";
  EXPECT_GE(slow.caught[0], 0) << "the slow robot catches target 1";
  EXPECT_LT(slow.caught[1], 0);
  // Initially the slow robot heads for target 2 (it passes (7,7), where target 2 started).
  bool toward_2 = false;
  for (const auto& p : slow.robot) toward_2 = toward_2 || (p.cell[0] >= 9 && p.cell[1] == 7);
  EXPECT_TRUE(toward_2);
  EXPECT_EQ(fast.collisions + slow.collisions, 0);
}

}  // namespace
}  // namespace binn::lattice
