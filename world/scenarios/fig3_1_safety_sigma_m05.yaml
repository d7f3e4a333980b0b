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
  - {robot: r1, avoids: [6.5, 5.5, 9.5, 8.5]}   # keeps off the squeeze: measured clearance 1.21 m (sigma = -1: 0.55)
  - {robot: r1, path_longer_than: 21}           # a longer way than sigma = -1: measured 23.8 m
  - robot: r1
    path_shorter_than: 24.8   # measured 23.8 m: the path of sigma = -0.7 (fig3_1_safety_sigma_m07.yaml), to the tick
    deviation:
      thesis: {path_longer_than: 24.8}   # sigma = -0.5 takes a longer path than -0.7 (26 against 19 steps): a cell more at least
      why: >-
        with B = D = 1 both thresholds make every neighbour of an obstacle negative and neither reaches a cell
        further (that needs an inhibitory input above A); docs/reproduction.md, "Why the safety model cannot squeeze"
