# A car (thesis ch. 5: x, y, θ lattice connected only along its six motion primitives — forward
# and backward, straight or at the minimum turning radius) drives from the south-west corner
# of a yard to a bay in the north-east, arriving facing north. The world drives its body only
# along its heading.
name: car-park
world: {width: 12, height: 9, resolution: 0.25}
time: {dt: 0.05, max: 60}
obstacles:
  - {id: island, rect: [5.0, 3.0, 7.0, 5.0]}
targets:
  - {id: bay, at: [9.5, 6.5, 90]}
robots:
  - {id: car, kind: car, footprint: [1.0, 0.5], turning_radius: 1.9, start: [2.0, 2.0, 0], target: bay, speed: 1.0}
