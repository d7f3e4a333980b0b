# Thesis fig. 4.2: a robot with a long footprint (4 x 0.9 blocks) stands in a dead-end corridor
# 3 blocks wide, facing its closed end; its target is the same place, facing out. It cannot
# turn inside (across the corridor is forbidden at every point of it), so the thesis' robot
# backs out, turns outside and comes back in. Geometry as the engine test
# Holonomic.Fig4_2_TurnsAroundOutsideADeadEnd (cells + 1). x, y, θ lattice, 24 heading bins,
# A = 50.
name: fig4_2_dead_end
world: {width: 21, height: 21, resolution: 1.0}
time: {dt: 0.05, max: 90}
obstacles:
  - {id: side_south, rect: [1.5, 8.5, 13.5, 9.5]}
  - {id: side_north, rect: [1.5, 12.5, 13.5, 13.5]}
  - {id: closed_end, rect: [1.5, 9.5, 2.5, 12.5]}
targets:
  - {id: facing_out, at: [6, 11, 0]}
robots:
  - {id: r1, kind: holonomic, footprint: [4.0, 0.9], start: [6, 11, 180], target: facing_out, speed: 2}
expect:
  - {robot: r1, passes: [14, 0, 21, 21]}   # it leaves the corridor (x > 13.5) to turn
