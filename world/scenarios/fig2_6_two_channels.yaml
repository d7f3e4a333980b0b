# Thesis fig. 2.6: a wall across the workspace has two channels, split by a column. A row of
# obstacles stands in the left channel; after 0.5 min it slides right at 20 blocks/min and
# closes the right channel. The target runs back and forth above the wall at 10 blocks/min;
# the robot (20 blocks/min) starts below. Thesis: the robot heads for the right channel, turns
# back when it closes, and catches the target through the left one, without a collision.
# One block = 1 m, one thesis minute = 1 s, thesis coordinates + 1 (walls at 0); geometry as
# tests/claims/thesis_scenes.hpp (two_channels), the row 9 cells long so that it never
# overlaps the column.
name: fig2_6_two_channels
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
  - {id: r1, radius: 0.2, start: [15, 2], target: t1, speed: 20, grid_speed: true}
expect:
  - {robot: r1, passes: [15.5, 12, 24.5, 19.4]}   # first toward the right channel
  - {robot: r1, passes: [5.5, 19.5, 14.5, 20.5]}  # then through the left one
  - {robot: r1, passes: [13.7, 8.7, 16.3, 19.4]}  # it skirts the column closely (measured 0.31 m; fig. 3.2's safety model keeps 1.15)
