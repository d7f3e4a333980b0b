# Beyond the thesis: eight point robots on a circle of radius 6 m in a 16 m x 16 m room, each
# crossing to the opposite point, so all eight meet in the middle. Each plans on its own x, y
# lattice and treats the other seven as moving obstacles (DDS states); no central planner.
name: room_eight_robots
world: {width: 16, height: 16, resolution: 0.5}
time: {dt: 0.05, max: 120}
targets:
  - {id: t1, at: [2.0, 8.0]}
  - {id: t2, at: [3.76, 3.76]}
  - {id: t3, at: [8.0, 2.0]}
  - {id: t4, at: [12.24, 3.76]}
  - {id: t5, at: [14.0, 8.0]}
  - {id: t6, at: [12.24, 12.24]}
  - {id: t7, at: [8.0, 14.0]}
  - {id: t8, at: [3.76, 12.24]}
robots:
  - {id: r1, radius: 0.3, start: [14.0, 8.0], target: t1, speed: 1.0, peer_horizon: 3}
  - {id: r2, radius: 0.3, start: [12.24, 12.24], target: t2, speed: 1.0, peer_horizon: 3}
  - {id: r3, radius: 0.3, start: [8.0, 14.0], target: t3, speed: 1.0, peer_horizon: 3}
  - {id: r4, radius: 0.3, start: [3.76, 12.24], target: t4, speed: 1.0, peer_horizon: 3}
  - {id: r5, radius: 0.3, start: [2.0, 8.0], target: t5, speed: 1.0, peer_horizon: 3}
  - {id: r6, radius: 0.3, start: [3.76, 3.76], target: t6, speed: 1.0, peer_horizon: 3}
  - {id: r7, radius: 0.3, start: [8.0, 2.0], target: t7, speed: 1.0, peer_horizon: 3}
  - {id: r8, radius: 0.3, start: [12.24, 3.76], target: t8, speed: 1.0, peer_horizon: 3}
expect:  # they did have to meet: every path passes the room's centre square
  - {robot: r1, passes: [5, 5, 11, 11]}
  - {robot: r2, passes: [5, 5, 11, 11]}
  - {robot: r3, passes: [5, 5, 11, 11]}
  - {robot: r4, passes: [5, 5, 11, 11]}
  - {robot: r5, passes: [5, 5, 11, 11]}
  - {robot: r6, passes: [5, 5, 11, 11]}
  - {robot: r7, passes: [5, 5, 11, 11]}
  - {robot: r8, passes: [5, 5, 11, 11]}
