# Thesis fig. 3.11: fig. 3.9's scene with the safety model, beta = 0.1, sigma = -0.7: target 1
# again without collision, with more clearance from the obstacles.
name: fig3_11_arm_sudden_obstacle_safe
world: {width: 6, height: 6, resolution: 0.25}
time: {dt: 0.01, max: 15}
obstacles:
  - {id: below, circle: [3, 1.5, 0.1]}
  - {id: right, circle: [3.8, 3, 0.1], present: false}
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
    model: {name: safety, A: 20, E: 80, beta: 0.1, sigma: -0.7}
events:
  - {when: {robot: arm, enters: [3, 0, 6, 4.3]}, add: right}
expect:
  - {robot: arm, catches_first: target1}
