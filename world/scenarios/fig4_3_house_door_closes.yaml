# Thesis fig. 4.3 (door C closed), as an event: door C (y 12.5–17.5) closes 2 s into the run,
# while the robot is still on its way to it. The landscape changes at once (no replanning
# step): the robot turns away and goes round through the far door (y 22.5–27.5), never
# entering door C. Same house as fig4_3_house_door_open.yaml.
name: fig4_3_house_door_closes
world: {width: 30, height: 30, resolution: 1.0}
time: {dt: 0.05, max: 120}
obstacles:
  - {id: wall_low, rect: [14.5, 0, 15.5, 12.5]}
  - {id: wall_mid, rect: [14.5, 17.5, 15.5, 22.5]}
  - {id: wall_top, rect: [14.5, 27.5, 15.5, 30]}
  - {id: door_c, rect: [14.5, 12.5, 15.5, 17.5], present: false}   # open until the event
  - {id: dead_end_left, rect: [3.5, 7.5, 11.5, 8.5]}
  - {id: dead_end_left_side, rect: [10.5, 8.5, 11.5, 12.5]}
  - {id: dead_end_right, rect: [18.5, 7.5, 26.5, 8.5]}
targets:
  - {id: room, at: [24, 4, 0]}
robots:
  - {id: r1, kind: holonomic, footprint: [2.0, 0.8], start: [6, 4, 0], target: room, speed: 1.5}
events:
  - {at: 2.0, close: door_c}
expect:
  - {robot: r1, avoids: [14.5, 12.5, 15.5, 17.5]}  # never in door C
  - {robot: r1, passes: [13, 22.5, 17, 27.5]}      # round through the far door
