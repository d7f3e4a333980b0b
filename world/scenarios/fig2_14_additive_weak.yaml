# Thesis fig. 2.14 (ch. 2.5.3, the model comparison): the target starts at (10, 5) and runs a
# 75-block route at 25 blocks/min to (20, 29), which it reaches at t = 3 and leaves the
# workspace; the robot (20 blocks/min, from (0, 0)) is slower, so it catches the target only
# if it finds a shorter route. Model: additive, A = 1, mu = 0.01. Thesis: the robot stops at (12, 5) and never catches it.
# One block = 1 m, one thesis minute = 1 s; thesis coordinates + 1 (walls at 0). Route as
# tests/claims/thesis_scenes.hpp (leaving_target): it turns back above its first leg, so a
# robot aiming at the target meets it head-on and one following its trail stays behind.
name: fig2_14_additive_weak
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 4}
targets:
  - {id: t1, at: [11, 6], path: [[26, 6], [26, 10], [4, 10], [4, 26], [21, 30]], speed: 25, until: 3.0}
robots:
  - {id: r1, radius: 0.2, start: [1, 1], target: t1, speed: 20, grid_speed: true, model: {name: additive, A: 1, mu: 0.01}}
success: {reach: none}
expect:
  - {robot: r1, reaches: false}
  - {robot: r1, passes: [24, 5, 27, 7]}   # it follows the trail to the route's first corner (25, 5)
  - robot: r1
    ends_in: [24, 8, 27, 11]   # measured: it ends at (26, 10), near the route's second corner
    deviation:
      thesis: {ends_in: [12, 5, 14, 7]}   # it stops at (12, 5) (thesis coordinates; (13, 6) here)
      why: >-
        the target's route is rebuilt from the thesis' text (its figure gives no coordinates); on it the trail
        the weak additive model follows lives longer, and the robot follows it to the route's first corner
        before it stalls
