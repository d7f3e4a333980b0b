# Thesis fig. 2.15 (ch. 2.5.3, the model comparison): the target starts at (10, 5) and runs a
# 75-block route at 25 blocks/min to (20, 29), which it reaches at t = 3 and leaves the
# workspace; the robot (20 blocks/min, from (0, 0)) is slower, so it catches the target only
# if it finds a shorter route. Model: Glasius et al.'s model, gamma = 0.1. Thesis: the robot ends at (20, 6) and fails to catch it.
# One block = 1 m, one thesis minute = 1 s; thesis coordinates + 1 (walls at 0). Route as
# tests/claims/thesis_scenes.hpp (leaving_target): it turns back above its first leg, so a
# robot aiming at the target meets it head-on and one following its trail stays behind.
name: fig2_15_glasius
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 4}
targets:
  - {id: t1, at: [11, 6], path: [[26, 6], [26, 10], [4, 10], [4, 26], [21, 30]], speed: 25, until: 3.0}
robots:
  - {id: r1, radius: 0.2, start: [1, 1], target: t1, speed: 20, grid_speed: true, model: {name: glasius, gamma: 0.1}}
success: {reach: none}
expect:
  - {robot: r1, reaches: false}
  - {robot: r1, passes: [24, 5, 27, 7]}   # it follows the trail to the route's first corner (25, 5)
  - robot: r1
    ends_in: [23, 8, 26, 11]   # measured: it ends at (25, 10), near the route's second corner
    deviation:
      thesis: {ends_in: [20, 6, 22, 8]}   # it stops at (20, 6) (thesis coordinates; (21, 7) here)
      why: >-
        the target's route is rebuilt from the thesis' text (its figure gives no coordinates); on it Glasius'
        model keeps the trail's activity long enough for the robot to follow it to the route's first corner
        before it stalls
