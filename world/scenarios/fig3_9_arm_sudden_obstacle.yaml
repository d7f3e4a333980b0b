# Thesis figs. 3.9/3.10 (A = 20, E = 80): a disc at (0, -1.5) from the shoulder; while the arm
# heads for target 2 through the wrap-around, a disc appears at (0.8, 0) in front of link 1
# (when the tip enters y <= 1.3 m above the shoulder, at about (26, 26) degrees: the Box2D arm
# needs some 9 degrees to stop at this speed, so 8 degrees earlier than the engine test): the arm turns back
# and reaches target 1 the long way round, without collision.
name: fig3_9_arm_sudden_obstacle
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
    clearance: 0.05              # m: the links grown by this in the joint lattice, room for tracking error
    model: {A: 20, E: 80}
events:
  - {when: {robot: arm, enters: [3, 0, 6, 4.3]}, add: right}
expect:
  - {robot: arm, catches_first: target1}
