# Thesis fig. 5.2 (parallel parking on a narrow road): a car-like robot (3 x 1.2 blocks, turning
# radius 7.6 blocks, the six motion primitives of ch. 5) parks between two parked cars 8 blocks
# apart, against the kerb. Geometry as the engine test Car.Fig5_2_ParallelParkingWideAndNarrow
# (coordinates + 1; the base point on the rear axle, 1 block from the back), with the road's
# far side 6 blocks from the kerb (fig5_2_parking_wide.yaml: an open area).
name: fig5_2_parking_narrow
world: {width: 41, height: 31, resolution: 1.0}
time: {dt: 0.05, max: 120}
obstacles:
  - {id: kerb, rect: [0, 1.5, 41, 2.5]}
  - {id: parked_west, rect: [10.5, 3.5, 14.5, 5.5]}
  - {id: parked_east, rect: [22.5, 3.5, 26.5, 5.5]}
  - {id: far_side, rect: [0, 8.5, 41, 9.5]}
targets:
  - {id: slot, at: [18, 5, 0]}
robots:
  - {id: car, kind: car, footprint: [3.0, 1.2], base: [-1.0, 0], turning_radius: 7.6, start: [5, 7, 0], target: slot, speed: 2}
expect:
  - {robot: car, primitives_only: true}
