# Two point robots swap ends of a 6 m × 4 m room: each is the other's moving obstacle.
name: swap
world: {width: 6, height: 4, resolution: 0.25}
time: {dt: 0.05, max: 40}
targets:
  - {id: east, at: [5.0, 2.0]}
  - {id: west, at: [1.0, 2.0]}
robots:
  - {id: r1, radius: 0.25, start: [1.0, 2.0], target: east, speed: 1.0}
  - {id: r2, radius: 0.25, start: [5.0, 2.0], target: west, speed: 1.0}
