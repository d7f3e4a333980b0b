# Thesis fig. 2.16 (ch. 2.5.3, the model comparison): the target starts at (10, 5) and runs a
# 75-block route at 25 blocks/min to (20, 29), which it reaches at t = 3 and leaves the
# workspace; the robot (20 blocks/min, from (0, 0)) is slower, so it catches the target only
# if it finds a shorter route. Model: shunting, A = 1, mu = 0.1. Thesis: the robot follows the target's route and does not catch it.
# One block = 1 m, one thesis minute = 1 s; thesis coordinates + 1 (walls at 0). Route as
# tests/claims/thesis_scenes.hpp (leaving_target): it turns back above its first leg, so a
# robot aiming at the target meets it head-on and one following its trail stays behind.
name: fig2_16_shunting_weak
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 4}
targets:
  - {id: t1, at: [11, 6], path: [[26, 6], [26, 10], [4, 10], [4, 26], [21, 30]], speed: 25, until: 3.0}
robots:
  - {id: r1, radius: 0.2, start: [1, 1], target: t1, speed: 20, grid_speed: true, model: {name: shunting, A: 1, mu: 0.1}}
success: {reach: none}
expect:
  - {robot: r1, reaches: false}
  - {robot: r1, passes: [24, 5, 27, 7]}   # it follows the trail to the route's first corner (25, 5)
