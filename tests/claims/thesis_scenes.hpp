#pragma once
// The thesis' dynamic experiments (ch. 2–3) as engine scenes. Where the thesis gives only a
// figure, the geometry is built here to match its description; docs/reproduction.md says how.
// Units: one cell = one "block", one time unit = one "minute".

#include "binn/lattice/scene.hpp"

namespace binn::test {

using namespace binn::lattice;

/// Figs. 2.3/2.4 and 2.8–2.11: 30×30, no obstacles, the target from (5,5) at 25 blocks/min
/// through (16,16) and (20,21) (where the thesis shows its landscapes) to (25,25), where it
/// stops; the robot from (0,0). The first leg bends through (12,4) so that following the
/// target's trail and aiming at it give different paths.
inline Scene tracking(double robot_speed, double A = 10, double mu = 1) {
  Scene s;
  s.shape = Shape::grid2d(30, 30);
  SceneTarget t;
  t.id = "t1";
  t.route.points = {{5, 5, 0}, {12, 4, 0}, {16, 16, 0}, {20, 21, 0}, {25, 25, 0}};
  t.route.speed = 25;
  s.targets.push_back(t);
  s.robot.start = {0, 0, 0};
  s.robot.speed = robot_speed;
  s.model.A = A;
  s.model.mu = mu;
  s.duration = 8;
  return s;
}

/// Fig. 2.6 / 3.2: two channels through a wall at y = 19 (left x 5..13, right x 15..23,
/// split by a static column at x = 14 that reaches down to y = 9). Ten obstacles stand in the
/// left channel (5..14, 19) for 0.5 min, then move right at 20 blocks/min and stop at
/// (14..23, 19), closing the right channel. The target runs back and forth (4,25)–(24,25) at
/// 10 blocks/min; the robot starts at (14,1) at 20 blocks/min.
inline Scene two_channels() {
  Scene s;
  s.shape = Shape::grid2d(30, 30);
  for (int x = 0; x <= 4; ++x) s.static_obstacles.push_back({x, 19, 0});
  for (int x = 24; x <= 29; ++x) s.static_obstacles.push_back({x, 19, 0});
  for (int y = 9; y <= 19; ++y) s.static_obstacles.push_back({14, y, 0});
  MovingObstacle row;
  for (int x = 5; x <= 14; ++x) row.cells.push_back({x, 19, 0});
  row.route.points = {{0, 0, 0}, {9, 0, 0}};
  row.route.speed = 20;
  row.route.delay = 0.5;
  s.moving_obstacles.push_back(row);
  SceneTarget t;
  t.id = "t1";
  t.route.points = {{4, 25, 0}, {24, 25, 0}};
  t.route.speed = 10;
  t.route.mode = Route::Mode::BackAndForth;
  s.targets.push_back(t);
  s.robot.start = {14, 1, 0};
  s.robot.speed = 20;
  s.duration = 10;
  return s;
}

/// Ch. 2.5.3: the target starts at (10,5) and runs a 75-block route at 25 blocks/min to
/// (20,29), which it reaches at t ≈ 3 and leaves; the robot (20 blocks/min, from (0,0)) can
/// catch it only by finding a shorter route. The route turns back above its first leg
/// ((25,5) → (25,9) → (3,9)), so a robot aiming at the target meets it head-on, and one
/// that follows its trail stays behind it.
inline Scene leaving_target(Model m, double A, double mu) {
  Scene s;
  s.shape = Shape::grid2d(30, 30);
  SceneTarget t;
  t.id = "t1";
  t.route.points = {{10, 5, 0}, {25, 5, 0}, {25, 9, 0}, {3, 9, 0}, {3, 25, 0}, {20, 29, 0}};
  t.route.speed = 25;
  t.vanish_at = 3.0;
  s.targets.push_back(t);
  s.robot.start = {0, 0, 0};
  s.robot.speed = 20;
  s.model.model = m;
  s.model.A = A;
  s.model.mu = mu;
  s.duration = 6;
  return s;
}

/// Fig. 3.1: 15×15, robot (0,0), target (14,14). Two blocks beside the diagonal leave a
/// corner-to-corner squeeze at (6,5) that the shortest path clips, with wide ways around them;
/// the target sits in a pocket (walls x = 12, y = 12..13 and y = 12, x = 13..14) whose only
/// entrance, (12,14), every path must squeeze through.
inline Scene clearance_case(Model m, double sigma, double beta = 1.0) {
  Scene s;
  s.shape = Shape::grid2d(15, 15);
  for (int x = 3; x <= 5; ++x)
    for (int y = 6; y <= 8; ++y) s.static_obstacles.push_back({x, y, 0});
  for (int x = 7; x <= 9; ++x)
    for (int y = 2; y <= 4; ++y) s.static_obstacles.push_back({x, y, 0});
  for (int y = 12; y <= 13; ++y) s.static_obstacles.push_back({12, y, 0});
  for (int x = 13; x <= 14; ++x) s.static_obstacles.push_back({x, 12, 0});
  SceneTarget t;
  t.id = "t1";
  t.route.points = {{14, 14, 0}};
  s.targets.push_back(t);
  s.robot.start = {0, 0, 0};
  s.robot.speed = 10;
  s.model.model = m;
  s.model.sigma = sigma;
  s.model.beta = beta;
  s.duration = 10;
  return s;
}

}  // namespace binn::test
