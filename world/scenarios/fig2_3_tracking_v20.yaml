# Thesis figs. 2.3/2.4 (robot speed 20): a point robot chases a target that runs a bent route at 25
# blocks/min and stops at (25, 25); no obstacles; shunting model, A = 10, B = D = 1, mu = 1,
# E = 100. One block = 1 m, one thesis minute = 1 s (so the lattice's dynamics relative to the
# motion are the thesis'); thesis coordinates + 1 (the world's walls are at 0). The thesis'
# claim across the three speeds: the faster robot catches sooner (thesis: 0.67 / 2.04 / 3.06
# min at 30 / 20 / 10); the windows below do not overlap, so together they assert the order.
# Route as tests/claims/thesis_scenes.hpp (tracking).
name: fig2_3_tracking_v20
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 8}
targets:
  - {id: t1, at: [6, 6], path: [[13, 5], [17, 17], [21, 22], [26, 26]], speed: 25}
robots:
  - {id: r1, radius: 0.2, start: [1, 1], target: t1, speed: 20, grid_speed: true}
expect:
  - {robot: r1, reaches_within: [1.6, 2.8]}    # binn measured 1.99 s
