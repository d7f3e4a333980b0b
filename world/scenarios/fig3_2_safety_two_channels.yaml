# Thesis fig. 3.2: the moving two-channel scene of fig. 2.6 planned with the safety model of
# eq. (3.4), beta = 0.01, sigma = -0.6. Thesis: a comfortable route, keeping clear of the
# obstacles, and the target caught. Same geometry as fig2_6_two_channels.yaml.
name: fig3_2_safety_two_channels
world: {width: 31, height: 31, resolution: 1.0}
time: {dt: 0.01, max: 10}
obstacles:
  - {id: wall_west, rect: [0, 19.5, 5.5, 20.5]}
  - {id: wall_east, rect: [24.5, 19.5, 31, 20.5]}
  - {id: column, rect: [14.5, 9.5, 15.5, 20.5]}
  - {id: row, rect: [5.5, 19.5, 14.5, 20.5], path: [[20, 20]], speed: 20, delay: 0.5}
targets:
  - {id: t1, at: [5, 26], path: [[25, 26]], speed: 10, mode: back-and-forth}
robots:
  - {id: r1, radius: 0.2, start: [15, 2], target: t1, speed: 20, grid_speed: true, model: {name: safety, beta: 0.01, sigma: -0.6}}
expect:
  - {robot: r1, passes: [15.5, 12, 24.5, 19.4]}   # first toward the right channel
  - {robot: r1, passes: [5.5, 19.5, 14.5, 20.5]}  # then through the left one
  - {robot: r1, avoids: [13.7, 8.7, 16.3, 19.4]}  # keeps clear of the column (measured 1.15 m; fig. 2.6's shunting robot: 0.31)
