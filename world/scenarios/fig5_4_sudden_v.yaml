# Thesis fig. 5.4: a car-like robot (fig. 5.2's: 3 x 1.2 blocks, turning radius 7.6 blocks, the
# six motion primitives) on its way from (6, 6) heading 90 degrees to (41, 26) heading 0; when it
# reaches the region where its free run passes heading ~30 degrees, a V of obstacles (apex
# (25, 20), open toward the car) appears in front of it: it backs away, goes round the V and
# arrives, primitives only, without collision. Geometry as the engine test
# Car.Fig5_4_SuddenVShapedObstacles (coordinates + 1).
name: fig5_4_sudden_v
world: {width: 51, height: 31, resolution: 1.0}
time: {dt: 0.05, max: 120}
obstacles:
  - {id: v_u0, rect: [24.5, 19.5, 25.5, 20.5], present: false}
  - {id: v_u1, rect: [23.5, 20.5, 24.5, 21.5], present: false}
  - {id: v_l1, rect: [23.5, 18.5, 24.5, 19.5], present: false}
  - {id: v_u2, rect: [22.5, 21.5, 23.5, 22.5], present: false}
  - {id: v_l2, rect: [22.5, 17.5, 23.5, 18.5], present: false}
  - {id: v_u3, rect: [21.5, 22.5, 22.5, 23.5], present: false}
  - {id: v_l3, rect: [21.5, 16.5, 22.5, 17.5], present: false}
  - {id: v_u4, rect: [20.5, 23.5, 21.5, 24.5], present: false}
  - {id: v_l4, rect: [20.5, 15.5, 21.5, 16.5], present: false}
  - {id: v_u5, rect: [19.5, 24.5, 20.5, 25.5], present: false}
  - {id: v_l5, rect: [19.5, 14.5, 20.5, 15.5], present: false}
targets:
  - {id: goal, at: [41, 26, 0]}
robots:
  - {id: car, kind: car, footprint: [3.0, 1.2], base: [-1.0, 0], turning_radius: 7.6, start: [6, 6, 90], target: goal, speed: 2}
events:
  - {when: {robot: car, enters: [12.5, 12.5, 16.5, 17.5]}, add: [v_u0, v_u1, v_u2, v_u3, v_u4, v_u5, v_l1, v_l2, v_l3, v_l4, v_l5]}
expect:
  - {robot: car, primitives_only: true}
  - {robot: car, path_longer_than: 46}   # the same run without the V: 45.7 m (measured)
