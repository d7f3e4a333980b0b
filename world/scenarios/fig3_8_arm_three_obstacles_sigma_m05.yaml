# Thesis fig. 3.8: three discs; safety model beta = 1, sigma = -0.5, more clearance: target 1 without collision.
# The arm of fig. 3.3 (fig3_3_arm_free.yaml); obstacles are discs of radius 0.1 m at the
# shoulder's (0.8, 0), (0, -1.5), (0, 1.5) m (the thesis gives no sizes).
name: fig3_8_arm_three_obstacles_sigma_m05
world: {width: 6, height: 6, resolution: 0.25}
time: {dt: 0.01, max: 10}
obstacles:
  - {id: right, circle: [3.8, 3, 0.1]}
  - {id: below, circle: [3, 1.5, 0.1]}
  - {id: above, circle: [3, 4.5, 0.1]}
targets:
  - {id: target1, joints: [300, 30]}
  - {id: target2, joints: [330, 330]}
robots:
  - id: arm
    kind: arm
    shoulder: [3, 3]
    links: [1.0, 1.1]
    link_radius: 0.05
    masses: [2, 1]
    start: [30, 30]
    targets: [target1, target2]
    catch: closest
    speed: 1.0
    model: {name: safety, A: 10, E: 50, beta: 1, sigma: -0.5}
expect:
  - {robot: arm, catches_first: target1}
  - {robot: arm, clearance_above: 0.1}
  - robot: arm
    clearance_below: 0.14   # measured 0.131 m, as sigma = -0.8 (fig3_7_arm_three_obstacles_sigma_m08.yaml)
    deviation:
      thesis: {clearance_above: 0.14}   # sigma = -0.5 is the safest: more clearance than -0.8, avoiding the small gate
      why: >-
        as in fig. 3.1: both thresholds make the obstacles' neighbouring joint cells negative and neither reaches
        a cell further, so the two plan the same path
