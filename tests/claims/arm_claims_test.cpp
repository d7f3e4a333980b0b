// The two-link arm in joint space (thesis ch. 3.3.3–3.3.4, figs. 3.3–3.11): l1 = 1, l2 = 1.1,
// 60×60 periodic joint lattice (6° per cell), start (30°, 30°), targets (300°, 30°) ("target
// 1") and (330°, 330°) ("target 2"), the closest one to be reached. Obstacles are discs of
// radius 0.1 m, the links capsules of radius 0.05 m (the thesis does not give sizes).
#include <gtest/gtest.h>

#include <cmath>

#include "binn/lattice/arm.hpp"
#include "binn/lattice/scene.hpp"

namespace binn::lattice {
namespace {

constexpr double kR = 0.1;
const Circle kRight{{0.8, 0.0}, kR}, kBelow{{0.0, -1.5}, kR}, kAbove{{0.0, 1.5}, kR};

Scene arm_scene(const std::vector<Circle>& obstacles, double A = 10, double E = 50) {
  Scene s;
  s.shape = arm_lattice(60);
  s.static_obstacles = blocked_cells(s.shape, arm_cspace(s.shape, ArmSpec{}, obstacles));
  SceneTarget t1, t2;
  t1.id = "target1";
  t1.route.points = {{50, 5, 0}};  // (300°, 30°)
  t2.id = "target2";
  t2.route.points = {{55, 55, 0}};  // (330°, 330°)
  s.targets = {t1, t2};
  s.goal = Scene::Goal::Closest;
  s.catch_distance = 0;
  s.robot.start = {5, 5, 0};  // (30°, 30°)
  s.robot.speed = 10;
  s.duration = 20;
  s.model.A = A;
  s.model.E = E;
  return s;
}

int reached(const SceneResult& r) { return r.caught[0] >= 0 ? 1 : (r.caught[1] >= 0 ? 2 : 0); }

// Independent check: at every executed joint configuration the links keep clear of every obstacle.
void expect_no_contact(const SceneResult& r, const Shape& s, const std::vector<Circle>& obstacles) {
  const ArmSpec arm;
  for (const auto& p : r.robot)
    for (const auto& o : obstacles)
      ASSERT_GT(arm_distance(arm, joint_angle(s, 0, p.cell[0]), joint_angle(s, 1, p.cell[1]), o.c), o.r + arm.link_radius)
          << p.cell[0] << "," << p.cell[1];
}

TEST(ArmClaims, ForwardKinematicsOfTheStartPose) {
  const ArmSpec arm;
  const Vec2 tip = arm_tip(arm, M_PI / 6, M_PI / 6);
  EXPECT_NEAR(tip.x, std::cos(M_PI / 6) + 1.1 * std::cos(M_PI / 3), 1e-12);
  EXPECT_NEAR(tip.y, 0.5 + 1.1 * std::sin(M_PI / 3), 1e-12);
}

// Fig. 3.3: no obstacles: the closest target, (330°, 330°), through the wrap-around 0° = 360°.
TEST(ArmClaims, Fig3_3_ReachesTheCloserTargetThroughTheWrapAround) {
  const Scene s = arm_scene({});
  const SceneResult r = run_scene(s);
  ASSERT_EQ(reached(r), 2);
  EXPECT_EQ(r.steps, 10) << "ten diagonal steps: (30,30) -> (0,0) -> (330,330)";
  bool wrapped = false;
  for (std::size_t i = 1; i < r.robot.size(); ++i) wrapped = wrapped || (r.robot[i - 1].cell[0] == 0 && r.robot[i].cell[0] == 59);
  EXPECT_TRUE(wrapped);
}

// Figs. 3.4/3.5: an obstacle at (0.8, 0) blocks that way: target 1 instead; with (0, −1.5) too, still.
TEST(ArmClaims, Fig3_4_3_5_ObstaclesSendTheArmToTheOtherTarget) {
  for (const auto& obstacles : {std::vector<Circle>{kRight}, std::vector<Circle>{kRight, kBelow}}) {
    const Scene s = arm_scene(obstacles);
    const SceneResult r = run_scene(s);
    ASSERT_EQ(reached(r), 1) << obstacles.size() << " obstacle(s)";
    EXPECT_EQ(r.collisions, 0);
    expect_no_contact(r, s.shape, obstacles);
  }
}

// Figs. 3.6–3.8's three discs: β = 0, then the safety model with β = 1 and σ = −0.8, −0.5.
struct ThreeDiscs {
  SceneResult shortest, comfortable, safest;
};
ThreeDiscs three_discs(const std::vector<Circle>& three) {
  Scene s = arm_scene(three);
  ThreeDiscs r;
  r.shortest = run_scene(s);
  s.model.model = Model::Safety;
  s.model.beta = 1;
  s.model.sigma = -0.8;
  r.comfortable = run_scene(s);
  s.model.sigma = -0.5;
  r.safest = run_scene(s);
  return r;
}

// Figs. 3.6–3.8: three obstacles; β = 0 gives the shortest path, β = 1 with σ = −0.8 a longer
// one with more clearance (joint-space cells). The thesis' σ = −0.5, safer still, is the
// deviation below.
TEST(ArmClaims, Fig3_6_3_7_ClearanceOrdering) {
  const std::vector<Circle> three{kRight, kBelow, kAbove};
  const auto [shortest, comfortable, safest] = three_discs(three);
  for (const auto* r : {&shortest, &comfortable, &safest}) {
    ASSERT_EQ(reached(*r), 1);
    expect_no_contact(*r, arm_scene(three).shape, three);
  }
  EXPECT_LE(shortest.min_clearance, 1.0) << "the shortest path runs along the obstacles' edges";
  EXPECT_GT(comfortable.min_clearance, shortest.min_clearance);
  EXPECT_GT(comfortable.length, shortest.length);
  EXPECT_GT(safest.min_clearance, shortest.min_clearance);
}

// Fig. 3.8, the thesis: σ = −0.5 is the safest, with more clearance than σ = −0.8 (it avoids
// the small gate). binn: σ = −0.5 plans exactly as σ = −0.8, for the reason of fig. 3.1
// (docs/reproduction.md, "Why the safety model cannot squeeze"): both make every neighbour of an
// obstacle negative and neither reaches a cell further. Asserted as measured, and the thesis'
// claim asserted false.
TEST(ArmClaims, Fig3_8_MeasuredDeviation_SigmaMinusHalfPlansAsMinusPointEight) {
  const auto [shortest, comfortable, safest] = three_discs({kRight, kBelow, kAbove});
  ASSERT_EQ(reached(comfortable), 1);
  ASSERT_EQ(reached(safest), 1);
  EXPECT_GT(safest.min_clearance, shortest.min_clearance) << "the safety model keeps clear (fails without its inhibition)";
  EXPECT_EQ(safest.length, comfortable.length);
  EXPECT_EQ(safest.min_clearance, comfortable.min_clearance);
  EXPECT_FALSE(safest.min_clearance > comfortable.min_clearance) << "the thesis' claim holds now: update docs/reproduction.md";
}

// Figs. 3.9–3.11 (A = 20, E = 80): obstacle (0, −1.5) static; while the arm heads for target 2
// an obstacle appears at (0.8, 0) in front of it: it turns and reaches target 1 without
// collision; with β = 0.1, σ = −0.7 with more clearance.
TEST(ArmClaims, Fig3_9_3_11_SuddenObstacleSendsTheArmToTheOtherTarget) {
  Scene s = arm_scene({kBelow}, 20, 80);
  SceneEvent ev;
  ev.on_enter = true;  // when θ1 <= 18° (cell 3) on the way to target 2
  ev.region_lo = {0, 0, 0};
  ev.region_hi = {3, 59, 0};
  ev.add_obstacles = blocked_cells(s.shape, arm_cspace(s.shape, ArmSpec{}, std::vector<Circle>{kRight}));
  s.events.push_back(ev);
  const SceneResult plain = run_scene(s);
  ASSERT_TRUE(std::isfinite(plain.event_time[0]));
  ASSERT_EQ(reached(plain), 1);
  EXPECT_EQ(plain.collisions, 0);
  expect_no_contact(plain, s.shape, {kBelow, kRight});
  s.model.model = Model::Safety;
  s.model.beta = 0.1;
  s.model.sigma = -0.7;
  const SceneResult safe = run_scene(s);
  ASSERT_EQ(reached(safe), 1);
  EXPECT_EQ(safe.collisions, 0);
  EXPECT_GT(safe.mean_clearance(), plain.mean_clearance());
}

}  // namespace
}  // namespace binn::lattice
