# Thesis fig. 2.2: a maze-solving problem on 17 x 17 neurons (the thesis uses a quarter of the
# Micromouse maze; binn a perfect 8 x 8-cell maze carved by a seeded depth-first search, as
# tests/unit/test_maps.hpp maze17). Thesis: the network finds the globally optimal route, with
# no local minimum to trap it. The shortest route is 84 moves (breadth-first search); the
# robot's path is checked against it (the body follows the lattice's cell-to-cell segments: 83.5 m).
# A detour into any dead end adds at least 2 m. Thesis parameters (A = 10, B = D = 1, mu = 1, E = 100);
# one block = 1 m; maze coordinates + 1.
name: fig2_2_maze
world: {width: 18, height: 18, resolution: 1.0}
time: {dt: 0.05, max: 60}
obstacles:
  - {id: w1, rect: [0.5, 0.5, 17.5, 1.5]}
  - {id: w2, rect: [0.5, 1.5, 1.5, 2.5]}
  - {id: w3, rect: [2.5, 1.5, 3.5, 2.5]}
  - {id: w4, rect: [6.5, 1.5, 7.5, 2.5]}
  - {id: w5, rect: [16.5, 1.5, 17.5, 2.5]}
  - {id: w6, rect: [0.5, 2.5, 1.5, 3.5]}
  - {id: w7, rect: [2.5, 2.5, 3.5, 3.5]}
  - {id: w8, rect: [4.5, 2.5, 5.5, 3.5]}
  - {id: w9, rect: [6.5, 2.5, 7.5, 3.5]}
  - {id: w10, rect: [8.5, 2.5, 13.5, 3.5]}
  - {id: w11, rect: [14.5, 2.5, 15.5, 3.5]}
  - {id: w12, rect: [16.5, 2.5, 17.5, 3.5]}
  - {id: w13, rect: [0.5, 3.5, 1.5, 4.5]}
  - {id: w14, rect: [4.5, 3.5, 5.5, 4.5]}
  - {id: w15, rect: [6.5, 3.5, 7.5, 4.5]}
  - {id: w16, rect: [8.5, 3.5, 9.5, 4.5]}
  - {id: w17, rect: [14.5, 3.5, 15.5, 4.5]}
  - {id: w18, rect: [16.5, 3.5, 17.5, 4.5]}
  - {id: w19, rect: [0.5, 4.5, 5.5, 5.5]}
  - {id: w20, rect: [6.5, 4.5, 9.5, 5.5]}
  - {id: w21, rect: [10.5, 4.5, 15.5, 5.5]}
  - {id: w22, rect: [16.5, 4.5, 17.5, 5.5]}
  - {id: w23, rect: [0.5, 5.5, 1.5, 6.5]}
  - {id: w24, rect: [4.5, 5.5, 5.5, 6.5]}
  - {id: w25, rect: [10.5, 5.5, 11.5, 6.5]}
  - {id: w26, rect: [12.5, 5.5, 13.5, 6.5]}
  - {id: w27, rect: [16.5, 5.5, 17.5, 6.5]}
  - {id: w28, rect: [0.5, 6.5, 3.5, 7.5]}
  - {id: w29, rect: [4.5, 6.5, 11.5, 7.5]}
  - {id: w30, rect: [12.5, 6.5, 13.5, 7.5]}
  - {id: w31, rect: [14.5, 6.5, 17.5, 7.5]}
  - {id: w32, rect: [0.5, 7.5, 1.5, 8.5]}
  - {id: w33, rect: [6.5, 7.5, 7.5, 8.5]}
  - {id: w34, rect: [12.5, 7.5, 13.5, 8.5]}
  - {id: w35, rect: [14.5, 7.5, 15.5, 8.5]}
  - {id: w36, rect: [16.5, 7.5, 17.5, 8.5]}
  - {id: w37, rect: [0.5, 8.5, 1.5, 9.5]}
  - {id: w38, rect: [2.5, 8.5, 7.5, 9.5]}
  - {id: w39, rect: [8.5, 8.5, 11.5, 9.5]}
  - {id: w40, rect: [12.5, 8.5, 13.5, 9.5]}
  - {id: w41, rect: [14.5, 8.5, 15.5, 9.5]}
  - {id: w42, rect: [16.5, 8.5, 17.5, 9.5]}
  - {id: w43, rect: [0.5, 9.5, 1.5, 10.5]}
  - {id: w44, rect: [4.5, 9.5, 5.5, 10.5]}
  - {id: w45, rect: [8.5, 9.5, 9.5, 10.5]}
  - {id: w46, rect: [10.5, 9.5, 11.5, 10.5]}
  - {id: w47, rect: [12.5, 9.5, 13.5, 10.5]}
  - {id: w48, rect: [16.5, 9.5, 17.5, 10.5]}
  - {id: w49, rect: [0.5, 10.5, 1.5, 11.5]}
  - {id: w50, rect: [2.5, 10.5, 3.5, 11.5]}
  - {id: w51, rect: [4.5, 10.5, 5.5, 11.5]}
  - {id: w52, rect: [6.5, 10.5, 9.5, 11.5]}
  - {id: w53, rect: [10.5, 10.5, 11.5, 11.5]}
  - {id: w54, rect: [12.5, 10.5, 15.5, 11.5]}
  - {id: w55, rect: [16.5, 10.5, 17.5, 11.5]}
  - {id: w56, rect: [0.5, 11.5, 1.5, 12.5]}
  - {id: w57, rect: [2.5, 11.5, 3.5, 12.5]}
  - {id: w58, rect: [6.5, 11.5, 7.5, 12.5]}
  - {id: w59, rect: [10.5, 11.5, 11.5, 12.5]}
  - {id: w60, rect: [16.5, 11.5, 17.5, 12.5]}
  - {id: w61, rect: [0.5, 12.5, 1.5, 13.5]}
  - {id: w62, rect: [2.5, 12.5, 7.5, 13.5]}
  - {id: w63, rect: [8.5, 12.5, 9.5, 13.5]}
  - {id: w64, rect: [10.5, 12.5, 17.5, 13.5]}
  - {id: w65, rect: [0.5, 13.5, 1.5, 14.5]}
  - {id: w66, rect: [4.5, 13.5, 5.5, 14.5]}
  - {id: w67, rect: [8.5, 13.5, 9.5, 14.5]}
  - {id: w68, rect: [10.5, 13.5, 11.5, 14.5]}
  - {id: w69, rect: [14.5, 13.5, 15.5, 14.5]}
  - {id: w70, rect: [16.5, 13.5, 17.5, 14.5]}
  - {id: w71, rect: [0.5, 14.5, 3.5, 15.5]}
  - {id: w72, rect: [4.5, 14.5, 5.5, 15.5]}
  - {id: w73, rect: [6.5, 14.5, 9.5, 15.5]}
  - {id: w74, rect: [10.5, 14.5, 11.5, 15.5]}
  - {id: w75, rect: [12.5, 14.5, 13.5, 15.5]}
  - {id: w76, rect: [14.5, 14.5, 15.5, 15.5]}
  - {id: w77, rect: [16.5, 14.5, 17.5, 15.5]}
  - {id: w78, rect: [0.5, 15.5, 1.5, 16.5]}
  - {id: w79, rect: [6.5, 15.5, 7.5, 16.5]}
  - {id: w80, rect: [12.5, 15.5, 13.5, 16.5]}
  - {id: w81, rect: [16.5, 15.5, 17.5, 16.5]}
  - {id: w82, rect: [0.5, 16.5, 17.5, 17.5]}
targets:
  - {id: centre, at: [10, 10]}
robots:
  - {id: r1, radius: 0.2, start: [2, 2], target: centre, speed: 5, grid_speed: true}
expect:
  - {robot: r1, path_shorter_than: 85.5}   # no detour into a dead end: 84 moves (measured 83.5 m)
