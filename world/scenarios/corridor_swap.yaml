# Beyond the thesis: two robots swap ends of a 3 m wide, 14 m long corridor, so they must pass
# each other inside it (3 m: a robot sees its peer as a disc of ~1.7 m — both radii and a
# cell of clearance — beside a free band 2.4 m wide; at 2 m the band is 1.4 m and they push
# against each other on the centre line until time runs out). Each sees the other only as a
# moving obstacle; the one whose id sorts later keeps an extra cell of clearance
# (world/README.md), which breaks the mirror symmetry.
name: corridor_swap
world: {width: 16, height: 6, resolution: 0.25}
time: {dt: 0.05, max: 90}
obstacles:
  - {id: wall_south, rect: [1, 0, 15, 1.5]}
  - {id: wall_north, rect: [1, 4.5, 15, 6]}
targets:
  - {id: east, at: [15.5, 3]}
  - {id: west, at: [0.5, 3]}
robots:
  - {id: r1, radius: 0.3, start: [0.5, 3], target: east, speed: 1.0, peer_horizon: 3}
  - {id: r2, radius: 0.3, start: [15.5, 3], target: west, speed: 1.0, peer_horizon: 3}
expect:  # they passed each other inside the corridor, not around it (there is no way around)
  - {robot: r1, passes: [6, 1.5, 10, 4.5]}
  - {robot: r2, passes: [6, 1.5, 10, 4.5]}
