# Thesis fig. 4.4: a robot with a footprint (2 x 0.8 blocks, x, y, θ lattice, 24 heading bins,
# A = 50) is on its way to (27, 17) facing 180° when a V of obstacles, open toward it, appears
# in front of it. Thesis: the robot backs away, goes round the V and arrives, without a
# collision. As in the engine test HolonomicClaims.Fig4_4_SuddenVShapedObstacles, the V
# (apex (18, 16)) appears when the robot reaches the configuration where the thesis drops it,
# near (11, 14); here: when its base point enters the cell square around it. One block = 1 m,
# one thesis minute = 1 s, thesis coordinates + 1 (walls at 0).
name: fig4_4_sudden_v
world: {width: 31, height: 21, resolution: 1.0}
time: {dt: 0.01, max: 20}
obstacles:
  - {id: v1, cell: [19, 17], present: false}
  - {id: v2, cell: [18, 18], present: false}
  - {id: v3, cell: [18, 16], present: false}
  - {id: v4, cell: [17, 19], present: false}
  - {id: v5, cell: [17, 15], present: false}
  - {id: v6, cell: [16, 20], present: false}
  - {id: v7, cell: [16, 14], present: false}
  - {id: v8, cell: [15, 21], present: false}
  - {id: v9, cell: [15, 13], present: false}
targets:
  - {id: goal, at: [28, 18, 180]}
robots:
  - {id: r1, kind: holonomic, footprint: [2.0, 0.8], start: [3, 6, 0], target: goal, speed: 20}
events:
  - {when: {robot: r1, enters: [11.5, 14.5, 12.5, 15.5]}, add: [v1, v2, v3, v4, v5, v6, v7, v8, v9]}
expect:
  - {robot: r1, passes: [13, 8, 19, 11.5]}   # round below the V (it backed away first)
  - {robot: r1, path_longer_than: 36}        # the straight line is 27.7 m; measured 43.0
