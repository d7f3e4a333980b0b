# Thesis fig. 3.1 (sigma = -0.5): the safety model of eq. (3.4) (beta = 1) sets the robot's
# clearance from obstacles by the threshold sigma of its inhibitory connections. Two blocks
# beside the diagonal leave a corner-to-corner squeeze that the shortest path clips, with wide
# ways around them. Thesis: sigma <= -1 (B = D = 1) plans the plain shortest path; sigma = -0.7
# and -0.5 keep larger clearance on longer paths. Blocks as tests/claims/thesis_scenes.hpp
# (clearance_case), coordinates + 2: binn's world has walls at its edges, and the safety model
# makes every cell touching an obstacle negative, so start and target keep a cell from them.
# The thesis' pocket around the target (a squeeze every path must take) is left out here: the
# safety model cannot pass it (docs/reproduction.md, fig. 3.1; engine test
# Fig3_1_MeasuredDeviation_SafeRobotStopsBeforeAMandatorySqueeze).
name: fig3_1_safety_sigma_m05
world: {width: 18, height: 18, resolution: 1.0}
time: {dt: 0.01, max: 10}
obstacles:
  - {id: block_west, rect: [4.5, 7.5, 7.5, 10.5]}
  - {id: block_south, rect: [8.5, 3.5, 11.5, 6.5]}
targets:
  - {id: goal, at: [16, 16]}
robots:
  - {id: r1, radius: 0.2, start: [2, 2], target: goal, speed: 10, grid_speed: true, model: {name: safety, beta: 1, sigma: -0.5}}
expect:
  - {robot: r1, avoids: [6.5, 5.5, 9.5, 8.5]}   # keeps off the squeeze: measured clearance 1.14 m (sigma = -1: 0.55)
  - {robot: r1, path_longer_than: 21}           # a longer way: measured 23.1 m (sigma = -1: 19.5)
