# Beyond the thesis: a robot drives down a warehouse aisle between two racks while two carts
# cross it through gaps in the racks at the robot's own speed (1 m/s), each just as the robot
# comes near. The robot holds back or swerves for each (a cart is a kinematic Box2D body in the
# world and a moving obstacle in the robot's lattice) and arrives without touching one.
# (Carts shuttling back and forth all the time stall it: a cart leaves a wake of slightly
# negative activity that recovers in ~ln(0.9/ξ_far)/A — seconds where the landscape is ~1e-20,
# 60 cells from the target — so a lane crossed every few seconds stays a wall; docs/scenario-format.md.)
name: warehouse_aisle
world: {width: 24, height: 8, resolution: 0.25}
time: {dt: 0.05, max: 90}
obstacles:
  - {id: rack_south_1, rect: [2, 0.5, 7, 2.5]}
  - {id: rack_south_2, rect: [9, 0.5, 15, 2.5]}
  - {id: rack_south_3, rect: [17, 0.5, 22, 2.5]}
  - {id: rack_north_1, rect: [2, 5.5, 7, 7.5]}
  - {id: rack_north_2, rect: [9, 5.5, 15, 7.5]}
  - {id: rack_north_3, rect: [17, 5.5, 22, 7.5]}
  - {id: cart_1, rect: [7.3, 0.2, 8.7, 1.2], path: [[8, 7.3]], speed: 1.0, delay: 3}
  - {id: cart_2, rect: [15.3, 6.8, 16.7, 7.8], path: [[16, 0.7]], speed: 1.0, delay: 11}
targets:
  - {id: dock, at: [23, 4]}
robots:
  - {id: r1, radius: 0.3, start: [1, 4], target: dock, speed: 1.0}
expect:
  - {robot: r1, path_longer_than: 23}      # it swerved (the straight run is 22 m; measured 25.6)
  - {robot: r1, avoids: [0, 0, 24, 2.6]}   # never into a rack
  - {robot: r1, avoids: [0, 5.4, 24, 8]}
