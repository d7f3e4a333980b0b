# Beyond the thesis: the coordination rule with a robot parked on its goal in a 1-cell
# corridor that another must pass through. The parked robot steps aside (into the niche, or
# ahead of the other) and comes back to its goal.
name: mapf_parked_steps_aside
map: {file: maps/corridor-niche.map, cell: 1.0}
time: {dt: 0.05, max: 60}
targets:
  - {id: park, at: [5, 2]}
  - {id: end, at: [9, 2]}
robots:
  - {id: a, radius: 0.3, start: [5, 2], target: park, speed: 1.0}
  - {id: b, radius: 0.3, start: [1, 2], target: end, speed: 1.0}
success: {reach: all, max_collisions: 0, together: true}
expect:
  - {robot: b, passes: [4.5, 1.5, 5.5, 2.5]}   # b passed through a's goal
