# Thesis fig. 3.4: a disc at (0.8, 0) from the shoulder blocks the way to target 2 (the
# wrap-around): the arm reaches target 1, (300, 30) degrees, without collision.
# The arm of fig. 3.3 (fig3_3_arm_free.yaml); obstacles are discs of radius 0.1 m at the
# shoulder's (0.8, 0), (0, -1.5), (0, 1.5) m (the thesis gives no sizes).
name: fig3_4_arm_one_obstacle
world: {width: 6, height: 6, resolution: 0.25}
time: {dt: 0.01, max: 10}
obstacles:
  - {id: right, circle: [3.8, 3, 0.1]}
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
  - {robot: arm, catches_first: target1}
