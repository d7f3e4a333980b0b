# Thesis fig. 4.5 (robot speed 100): a robot with a footprint (x, y, θ lattice, 24 heading
# bins, A = 50) has two moving targets and catches whichever its landscape leads it to
# (catch: closest). Target 1 comes toward the robot at 30 blocks/min; target 2 runs away along
# x at 50. Thesis: the robot's speed decides: the robot at 100 blocks/min catches target 2 (it runs away, but the robot is fast enough to run it down).
# Routes as the engine test HolonomicClaims.Fig4_5_RobotSpeedDecidesWhichMovingTargetIsCaught
# (coordinates + 1; one block = 1 m, one thesis minute = 1 s).
name: fig4_5_two_targets_v100
world: {width: 32, height: 32, resolution: 1.0}
time: {dt: 0.01, max: 5}
targets:
  - {id: t1, at: [29, 3, 60], path: [[3, 11]], speed: 30}
  - {id: t2, at: [8, 8, 90], path: [[30, 8]], speed: 50}
robots:
  - {id: r1, kind: holonomic, footprint: [2.0, 0.8], start: [2, 2, 0], targets: [t1, t2], catch: closest, speed: 100}
expect:
  - {robot: r1, catches_first: t2}
