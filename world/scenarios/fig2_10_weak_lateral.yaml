# Thesis fig. 2.10: the tracking scene of figs. 2.3/2.4 (robot speed 10) with the model's
# parameters changed: A = 10, mu = 0.2. Thesis: more steps than mu = 1.
# Compared with fig2_3_tracking_v10.yaml (A = 10, mu = 1). One block = 1 m, one thesis minute
# = 1 s, thesis coordinates + 1.
name: fig2_10_weak_lateral
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 8}
targets:
  - {id: t1, at: [6, 6], path: [[13, 5], [17, 17], [21, 22], [26, 26]], speed: 25}
robots:
  - {id: r1, radius: 0.2, start: [1, 1], target: t1, speed: 10, grid_speed: true, model: {A: 10, mu: 0.2}}
expect:  # against fig2_3_tracking_v10.yaml (path 39.1 m)
  - {robot: r1, path_longer_than: 39.6}       # more steps: measured 40.2 m
