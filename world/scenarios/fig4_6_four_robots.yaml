# Thesis fig. 4.6: four robots with a footprint (x, y, θ lattices, 24 heading bins) in one
# 20 m × 20 m workspace, each treating the other three as moving obstacles. The thesis gives
# no positions; here they start at the corners and cross to the opposite ones, so all four
# meet in the middle. One block = 1 m; the thesis' 100 blocks/min is ~1.7 m/s.
name: fig4_6_four_robots
world: {width: 20, height: 20, resolution: 1.0}
time: {dt: 0.05, max: 120}
targets:
  - {id: ne, at: [17, 17, 0]}
  - {id: nw, at: [3, 17, 90]}
  - {id: sw, at: [3, 3, 180]}
  - {id: se, at: [17, 3, 270]}
robots:
  - {id: r1, kind: holonomic, footprint: [2.0, 0.8], start: [3, 3, 0], target: ne, speed: 1.5, peer_horizon: 5}
  - {id: r2, kind: holonomic, footprint: [2.0, 0.8], start: [17, 3, 90], target: nw, speed: 1.5, peer_horizon: 5}
  - {id: r3, kind: holonomic, footprint: [2.0, 0.8], start: [17, 17, 180], target: sw, speed: 1.5, peer_horizon: 5}
  - {id: r4, kind: holonomic, footprint: [2.0, 0.8], start: [3, 17, 270], target: se, speed: 1.5, peer_horizon: 5}
