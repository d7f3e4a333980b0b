# Beyond the thesis: a map as a ROS 2 user has one, the YAML and PGM image that Nav2's
# map_saver writes (maps/office.yaml: 0.05 m per pixel, origin (-3, -2), trinary thresholds
# 0.65 / 0.196: with map_saver's 0.25 its unknown grey 205 would read as free, in Nav2 as
# here, and binn-world warns). Two rooms on the left, a hall on the right with a desk and an unexplored store
# room (unknown pixels, blocked like walls), doors of 1 m. The lattice takes cells of 0.5 m
# (10 pixels; a cell is free only where all its pixels are). World coordinates here; a point of
# the map's frame is the world's point + (-3.25, -2.25) m (binn-world logs it). Four robots
# cross between the rooms and coordinate over binn/robot/intent.
name: nav2_office_map
map: {file: maps/office.yaml, cell: 0.5}
time: {dt: 0.05, max: 60}
targets:
  - {id: hall_east, at: [14.0, 2.0]}
  - {id: top_room, at: [2.0, 8.0]}
  - {id: bottom_room, at: [4.0, 1.5]}
  - {id: top_room_east, at: [6.0, 7.0]}
robots:
  - {id: r1, radius: 0.2, start: [2.0, 2.0], target: hall_east, speed: 1.0}
  - {id: r2, radius: 0.2, start: [14.0, 6.5], target: top_room, speed: 1.0}
  - {id: r3, radius: 0.2, start: [1.5, 7.5], target: bottom_room, speed: 1.0}
  - {id: r4, radius: 0.2, start: [12.0, 2.0], target: top_room_east, speed: 1.0}
success: {reach: all, max_collisions: 0}
expect:
  - {robot: r1, passes: [8.25, 2.25, 8.75, 3.25]}  # the lower door of the hall's wall
  - {robot: r2, passes: [8.25, 7.25, 8.75, 8.25]}  # the upper door
  - {robot: r3, passes: [3.25, 5.25, 4.25, 5.75]}  # the door between the left rooms
  - {robot: r4, passes: [8.25, 7.25, 8.75, 8.25]}
