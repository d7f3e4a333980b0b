# Beyond the thesis: the warehouse aisle of warehouse_aisle.yaml with both carts shuttling
# across it all the time (back and forth through the gaps in the racks at 0.5 m/s, never
# stopping). A cart's lane is blocked every few seconds; each time it clears, the freed cells
# start again from the resting level (binn's default `freed: reset`, docs/models.md "Freed
# cells") and pass the landscape's excitation on within one step, so the robot goes through
# soon after a pass: measured 25.8 s. With eq. (2.7)'s transient (`model: {freed: recover}`)
# a freed cell climbs back from about -1 at rate ~A and passes nothing on until it is above
# the far landscape (~1e-20): the robot waits out more passes and arrives at 37.2 s; the
# `freed: recover` copy in tests/data/ is a test that fails this file's 31 s bound.
# (Carts at 1 m/s, the robot's own speed: with `recover` the robot never arrives in 90 s;
# with `reset` it arrives but a cart coming back sweeps it up on the way, 4 contacts: the
# planner reacts to where a cart is, it does not predict where it will be.)
name: warehouse_aisle_shuttling
world: {width: 24, height: 8, resolution: 0.25}
time: {dt: 0.05, max: 90}
obstacles:
  - {id: rack_south_1, rect: [2, 0.5, 7, 2.5]}
  - {id: rack_south_2, rect: [9, 0.5, 15, 2.5]}
  - {id: rack_south_3, rect: [17, 0.5, 22, 2.5]}
  - {id: rack_north_1, rect: [2, 5.5, 7, 7.5]}
  - {id: rack_north_2, rect: [9, 5.5, 15, 7.5]}
  - {id: rack_north_3, rect: [17, 5.5, 22, 7.5]}
  - {id: cart_1, rect: [7.3, 0.2, 8.7, 1.2], path: [[8, 7.3]], speed: 0.5, mode: back-and-forth}
  - {id: cart_2, rect: [15.3, 6.8, 16.7, 7.8], path: [[16, 0.7]], speed: 0.5, delay: 3, mode: back-and-forth}
targets:
  - {id: dock, at: [23, 4]}
robots:
  - {id: r1, radius: 0.3, start: [1, 4], target: dock, speed: 1.0}
expect:
  - {robot: r1, reaches_within: [0, 31]}  # freed cells pass excitation at once (recover: 37.2 s)
  - {robot: r1, avoids: [0, 0, 24, 2.6]}   # never into a rack
  - {robot: r1, avoids: [0, 5.4, 24, 8]}
