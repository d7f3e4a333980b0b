# Thesis fig. 2.1: a point robot inside a concave U-shaped obstacle, the target beyond the U's
# bottom. Thesis: the robot leaves by the opening and goes round, never trapped (no local
# minimum), on a near-shortest path. Thesis parameters (A = 10, B = D = 1, mu = 1, E = 100);
# the U as tests/unit/test_maps.hpp u_trap (cells + 1); the shortest way round is 35.6 m
# (Dijkstra, 8-connected); the engine's path is 37.2.
name: fig2_1_u_trap
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.05, max: 60}
obstacles:
  - {id: u_bottom, rect: [8.5, 20.5, 22.5, 21.5]}
  - {id: u_west, rect: [8.5, 9.5, 9.5, 20.5]}
  - {id: u_east, rect: [21.5, 9.5, 22.5, 20.5]}
targets:
  - {id: beyond, at: [16, 28]}
robots:
  - {id: r1, radius: 0.2, start: [16, 18], target: beyond, speed: 5, grid_speed: true}
expect:
  - {robot: r1, passes: [9.5, 0, 21.5, 9.5]}   # out through the opening
  - {robot: r1, path_shorter_than: 41}         # within 15 % of the shortest way round
