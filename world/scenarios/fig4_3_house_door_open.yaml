# Thesis fig. 4.3 (door C open): a holonomic robot (x, y, θ lattice) crosses a house's middle
# wall to the room on the other side. Door C (y 12.5–17.5) is open, so it takes the short
# route through it; the far door (y 22.5–27.5) is the long way round. Geometry as the engine
# test Holonomic.Fig4_3_HouseDoorOpenShortRouteClosedLongRoute (one cell = 1 m), with a dead
# end on each side. fig4_3_house_door_closes.yaml closes door C while the robot is on its way.
name: fig4_3_house_door_open
world: {width: 30, height: 30, resolution: 1.0}
time: {dt: 0.05, max: 120}
obstacles:
  - {id: wall_low, rect: [14.5, 0, 15.5, 12.5]}
  - {id: wall_mid, rect: [14.5, 17.5, 15.5, 22.5]}
  - {id: wall_top, rect: [14.5, 27.5, 15.5, 30]}
  - {id: door_c, rect: [14.5, 12.5, 15.5, 17.5], present: false}
  - {id: dead_end_left, rect: [3.5, 7.5, 11.5, 8.5]}
  - {id: dead_end_left_side, rect: [10.5, 8.5, 11.5, 12.5]}
  - {id: dead_end_right, rect: [18.5, 7.5, 26.5, 8.5]}
targets:
  - {id: room, at: [24, 4, 0]}
robots:
  - {id: r1, kind: holonomic, footprint: [2.0, 0.8], start: [6, 4, 0], target: room, speed: 1.5}
expect:
  - {robot: r1, passes: [13, 12.5, 17, 17.5]}   # through door C
  - {robot: r1, avoids: [13, 22.5, 17, 27.5]}   # not the far door
