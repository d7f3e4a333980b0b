# Issue 21 target 4 (real-time capacity): eight holonomic robots on 60 x 60 x 24 lattices
# (60 m x 60 m at 1 m cells, 24 heading bins), on a circle of radius 24 m about the centre,
# each crossing to the opposite side. bench/realtime_capacity.sh runs it with --real-time 1.
name: realtime_eight_holonomic_60
world: {width: 60, height: 60, resolution: 1.0}
time: {dt: 0.05, max: 120}
targets:
  - {id: t1, at: [6, 25, 0]}
  - {id: t2, at: [17, 10, 0]}
  - {id: t3, at: [35, 6, 0]}
  - {id: t4, at: [50, 17, 0]}
  - {id: t5, at: [54, 35, 0]}
  - {id: t6, at: [43, 50, 0]}
  - {id: t7, at: [25, 54, 0]}
  - {id: t8, at: [10, 43, 0]}
robots:
  - {id: h1, kind: holonomic, footprint: [2.0, 0.8], start: [54, 35, 0], target: t1, speed: 1.5}
  - {id: h2, kind: holonomic, footprint: [2.0, 0.8], start: [43, 50, 0], target: t2, speed: 1.5}
  - {id: h3, kind: holonomic, footprint: [2.0, 0.8], start: [25, 54, 0], target: t3, speed: 1.5}
  - {id: h4, kind: holonomic, footprint: [2.0, 0.8], start: [10, 43, 0], target: t4, speed: 1.5}
  - {id: h5, kind: holonomic, footprint: [2.0, 0.8], start: [6, 25, 0], target: t5, speed: 1.5}
  - {id: h6, kind: holonomic, footprint: [2.0, 0.8], start: [17, 10, 0], target: t6, speed: 1.5}
  - {id: h7, kind: holonomic, footprint: [2.0, 0.8], start: [35, 6, 0], target: t7, speed: 1.5}
  - {id: h8, kind: holonomic, footprint: [2.0, 0.8], start: [50, 17, 0], target: t8, speed: 1.5}
