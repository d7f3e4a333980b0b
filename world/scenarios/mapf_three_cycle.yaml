# Beyond the thesis: the coordination rule on a 3-cycle. Three robots in a closed 2x2 block
# (one free cell) each take the next one's cell; a robot that moves into the free cell makes
# room for the one behind it.
name: mapf_three_cycle
map: {file: maps/two-by-two.map, cell: 1.0}
time: {dt: 0.05, max: 30}
targets:
  - {id: ta, at: [3, 3]}
  - {id: tb, at: [3, 2]}
  - {id: tc, at: [2, 2]}
robots:
  - {id: a, radius: 0.3, start: [2, 3], target: ta, speed: 1.0}
  - {id: b, radius: 0.3, start: [3, 3], target: tb, speed: 1.0}
  - {id: c, radius: 0.3, start: [3, 2], target: tc, speed: 1.0}
success: {reach: all, max_collisions: 0, together: true}
