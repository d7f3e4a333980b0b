# Thesis fig. 2.8: the tracking scene of figs. 2.3/2.4 (robot speed 10) with the model's
# parameters changed: A = 2, mu = 1: the gain B·mu·Σ(1/d)/A is 3.4, super-critical; binn refuses it unless allow_supercritical. Thesis: the activity saturates, the robot stops at (10, 10) and never catches the target.
# Compared with fig2_3_tracking_v10.yaml (A = 10, mu = 1). One block = 1 m, one thesis minute
# = 1 s, thesis coordinates + 1.
name: fig2_8_saturated
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 8}
targets:
  - {id: t1, at: [6, 6], path: [[13, 5], [17, 17], [21, 22], [26, 26]], speed: 25}
robots:
  - {id: r1, radius: 0.2, start: [1, 1], target: t1, speed: 10, grid_speed: true, model: {A: 2, mu: 1, allow_supercritical: true}}
success: {reach: none}
expect:
  - {robot: r1, reaches: false}   # binn measured: it crawls to (16, 15) and stays (thesis: stops at (10, 10))
