# Beyond the thesis: the coordination rule with a goal inside a 1-cell door. Robot a parks in
# the door (its goal); robot b must pass through it to reach the far room. a's priority stays
# lowest while it is on its goal, so b pushes it through the door and out of the way; a then
# comes back. Every robot on its goal at the end, at the same time.
name: mapf_goal_in_door
map: {file: maps/door.map, cell: 1.0}
time: {dt: 0.05, max: 60}
targets:
  - {id: door, at: [6, 3]}
  - {id: far, at: [11, 3]}
robots:
  - {id: a, radius: 0.3, start: [5, 3], target: door, speed: 1.0}
  - {id: b, radius: 0.3, start: [1, 3], target: far, speed: 1.0}
success: {reach: all, max_collisions: 0, together: true}
expect:
  - {robot: a, passes: [6.5, 0.5, 11.5, 5.5]}   # a left the door into the far room, and came back
  - {robot: b, passes: [5.5, 2.5, 6.5, 3.5]}    # b went through the door
