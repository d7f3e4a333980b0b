# Thesis fig. 3.3: the two-link arm (l1 = 1 m, l2 = 1.1 m) in its 60x60 periodic joint lattice
# (6 degrees per cell), no obstacles: from (30, 30) degrees it reaches the closer of two target
# configurations, (330, 330), through the wrap-around 0 = 360 degrees, ten diagonal cells.
# The world simulates the arm in Box2D (revolute joints driven by motor torque); binn-robot
# tracks its lattice path with the ch. 6 NN + PD controller.
name: fig3_3_arm_free
world: {width: 6, height: 6, resolution: 0.25}
time: {dt: 0.01, max: 10}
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
    model: {A: 10, E: 50}
expect:
  - {robot: arm, catches_first: target2}
