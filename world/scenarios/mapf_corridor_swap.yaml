# Beyond the thesis: the coordination rule (docs/multi-robot.md) on a head-on swap inside a
# 1-cell corridor between two rooms. Face to face in the corridor, neither can pass: the robot
# with the higher priority pushes the other back out into the east room (priority
# inheritance), where it steps aside and lets it by. One binn-robot process per robot.
name: mapf_corridor_swap
map: {file: maps/corridor-between-rooms.map, cell: 1.0}
time: {dt: 0.05, max: 60}
targets:
  - {id: east, at: [12, 2]}
  - {id: west, at: [1, 2]}
robots:
  - {id: a, radius: 0.3, start: [4, 2], target: east, speed: 1.0}
  - {id: b, radius: 0.3, start: [9, 2], target: west, speed: 1.0}
success: {reach: all, max_collisions: 0, together: true}
expect:
  - {robot: b, passes: [9.5, 0.5, 12.5, 3.5]}   # pushed back out into the east room first
