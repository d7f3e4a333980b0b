# Beyond the thesis: the coordination rule lets a robot follow another into the cell it is
# leaving, in the same step: two robots one cell apart drive down a corridor at 1 m/s and both
# arrive after the 8 m without waiting (a rule that kept a cell free between them would make
# the follower wait a step, ~1 s, each time).
name: mapf_following
map: {file: maps/corridor.map, cell: 1.0}
time: {dt: 0.05, max: 30}
targets:
  - {id: ta, at: [10, 2]}
  - {id: tb, at: [9, 2]}
robots:
  - {id: a, radius: 0.3, start: [2, 2], target: ta, speed: 1.0}
  - {id: b, radius: 0.3, start: [1, 2], target: tb, speed: 1.0}
success: {reach: all, max_collisions: 0, together: true}
expect:
  - {robot: a, reaches_within: [7.9, 8.5]}
  - {robot: b, reaches_within: [7.9, 8.5]}
