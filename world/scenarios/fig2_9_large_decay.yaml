# Thesis fig. 2.9: the tracking scene of figs. 2.3/2.4 (robot speed 10) with the model's
# parameters changed: A = 50, mu = 1. Thesis: a straighter path and a sooner catch than A = 10 (2.55 against 3.06 min).
# Compared with fig2_3_tracking_v10.yaml (A = 10, mu = 1). One block = 1 m, one thesis minute
# = 1 s, thesis coordinates + 1.
name: fig2_9_large_decay
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 8}
targets:
  - {id: t1, at: [6, 6], path: [[13, 5], [17, 17], [21, 22], [26, 26]], speed: 25}
robots:
  - {id: r1, radius: 0.2, start: [1, 1], target: t1, speed: 10, grid_speed: true, model: {A: 50, mu: 1}}
expect:  # against fig2_3_tracking_v10.yaml (3.10 s, path 39.1 m, 1.5 m from the trail's bend)
  - {robot: r1, reaches_within: [0, 2.9]}     # sooner: measured 2.68 s
  - {robot: r1, path_shorter_than: 38.1}      # straighter: measured 37.2 m
  - {robot: r1, avoids: [11, 3, 15, 7]}       # it aims at the target, far from the bend of its trail at (13, 5)
