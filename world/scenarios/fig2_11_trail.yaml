# Thesis fig. 2.11: the tracking scene of figs. 2.3/2.4 (robot speed 10) with the model's
# parameters changed: A = 2, mu = 0.2. Thesis: the robot follows the target's trail closely and catches it.
# Compared with fig2_3_tracking_v10.yaml (A = 10, mu = 1). One block = 1 m, one thesis minute
# = 1 s, thesis coordinates + 1.
name: fig2_11_trail
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 8}
targets:
  - {id: t1, at: [6, 6], path: [[13, 5], [17, 17], [21, 22], [26, 26]], speed: 25}
robots:
  - {id: r1, radius: 0.2, start: [1, 1], target: t1, speed: 10, grid_speed: true, model: {A: 2, mu: 0.2}}
expect:
  - {robot: r1, reaches_within: [0, 8]}       # it catches (measured 3.27 s)
  - {robot: r1, passes: [12, 4, 14, 6]}       # on the trail: through the bend at (13, 5) (measured 0.84 m from it)
