# Thesis fig. 2.5: the tracking scene of figs. 2.3/2.4 (robot speed 20, the same model
# parameters) with obstacles in the workspace. Thesis: the robot follows the target with
# obstacle avoidance; it takes more time than without obstacles, on a continuous route
# generally shorter than the target's (32.5 m). The thesis gives the obstacles only as a
# figure: binn places a wall across the robot's first, diagonal run (thesis cells (1..6, 2..3))
# and two blocks beside the target's route.
# One block = 1 m, one thesis minute = 1 s, thesis coordinates + 1.
name: fig2_5_tracking_obstacles
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 8}
obstacles:
  - {id: block_a, rect: [1.5, 2.5, 7.5, 4.5]}
  - {id: block_b, rect: [19.5, 12.5, 24.5, 14.5]}
  - {id: block_c, rect: [7.5, 15.5, 13.5, 17.5]}
targets:
  - {id: t1, at: [6, 6], path: [[13, 5], [17, 17], [21, 22], [26, 26]], speed: 25}
robots:
  - {id: r1, radius: 0.2, start: [1, 1], target: t1, speed: 20, grid_speed: true}
expect:  # against fig2_3_tracking_v20.yaml: 1.66 s without the obstacles
  - {robot: r1, reaches_within: [1.7, 4]}   # more time: measured 1.90 s
  - robot: r1
    path_longer_than: 32.5   # measured 42.6 m; the target's route is 32.5 m
    deviation:
      thesis: {path_shorter_than: 32.5}   # "the traveling path of the robot is generally shorter than that of the target"
      why: >-
        the robot starts 7 m behind the target's start ((1, 1) against (6, 6): the thesis' (0, 0) and (5, 5)) and
        the target's rebuilt route is nearly straight, so no shorter way exists; the robot follows its bends
