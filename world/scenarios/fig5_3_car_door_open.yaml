# Thesis fig. 5.3 (door L open: the short way through it): a car-like robot (x, y, θ lattice
# connected only along its six motion primitives, turning radius 7.6 blocks) crosses a wall
# with door L (y 8–14) and a far door (y 29–35) to the point opposite. binn's map is 41 x 41
# blocks (the thesis' 90 x 90 house, smaller), as the engine test
# Car.Fig5_3_HouseDoorLOpenShortClosedLong (cells + 1); the world drives the car one whole
# primitive at a time along its heading.
name: fig5_3_car_door_open
world: {width: 41, height: 41, resolution: 1.0}
time: {dt: 0.05, max: 120}
obstacles:
  - {id: wall_south, rect: [20.5, 0, 21.5, 7.5]}
  - {id: wall_mid, rect: [20.5, 14.5, 21.5, 28.5]}
  - {id: wall_north, rect: [20.5, 35.5, 21.5, 41]}
  - {id: door_l, rect: [20.5, 7.5, 21.5, 14.5], present: false}   # open
targets:
  - {id: east, at: [33, 11, 0]}
robots:
  - {id: car, kind: car, footprint: [3.0, 1.2], turning_radius: 7.6, start: [7, 11, 0], target: east, speed: 4}
expect:
  - {robot: car, primitives_only: true}
  - {robot: car, passes: [19, 7.5, 23, 14.5]}   # through door L
  - {robot: car, avoids: [19, 28.5, 23, 35.5]}  # not the far door
