# Thesis fig. 2.17 (ch. 2.5.3, the model comparison): the target starts at (10, 5) and runs a
# 75-block route at 25 blocks/min to (20, 29), which it reaches at t = 3 and leaves the
# workspace; the robot (20 blocks/min, from (0, 0)) is slower, so it catches the target only
# if it finds a shorter route. Model: additive, A = 50, mu = 1. Thesis: the robot travels a shorter route than the target and catches it.
# One block = 1 m, one thesis minute = 1 s; thesis coordinates + 1 (walls at 0). Route as
# tests/claims/thesis_scenes.hpp (leaving_target): it turns back above its first leg, so a
# robot aiming at the target meets it head-on and one following its trail stays behind.
name: fig2_17_additive_strong
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 4}
targets:
  - {id: t1, at: [11, 6], path: [[26, 6], [26, 10], [4, 10], [4, 26], [21, 30]], speed: 25, until: 3.0}
robots:
  - {id: r1, radius: 0.2, start: [1, 1], target: t1, speed: 20, grid_speed: true, model: {name: additive, A: 50, mu: 1}}
# binn over DDS does NOT reproduce the catch (the engine's scene driver does, at (19, 9) at
# t = 1.05: binn_claims_tests Ch2_5_3): the robot does go to meet the target head-on on its
# third leg, unlike the weak models, but is 2.0 m from it when it passes (t = 1.05 s) and then
# trails it out. A deviation (the world reports it as one; docs/reproduction.md).
success: {reach: none}
expect:
  - {robot: r1, passes: [18, 7, 22, 11]}   # head-on, at the third leg (thesis coords (17..21, 6..10))
  - robot: r1
    reaches: false
    deviation:
      thesis: {reaches: true}   # the robot catches the target, at (11, 15), by a shorter route
      why: >-
        a body that steers onto the target's line turns a tick later than the engine's robot, which jumps
        cell to cell (and catches at (19, 9)); it passes 2.0 m from the target on its third leg and trails it out
  - {robot: r1, avoids: [24, 5, 27, 7]}   # it cuts the route's first corner instead of trailing round it
