# binn's shunting-margin model (docs/models.md, issue 20 item 1): a wall across the room with a
# 2-cell gap on the straight line from start to target and a 9-cell opening 7 cells to the
# side. The thesis' shunting model (and binn's shunting-clearance, whose rule is local)
# squeezes through the gap, a cell from its sides (tests/unit/model_test.cpp,
# Models.ShuntingMarginSwingsWideWhereThereIsRoomAndSqueezesWhereItMust); shunting-margin's
# landscape damps the cells next to obstacles, so the robot swings wide through the middle of
# the opening (reached at 39.5 s). With margin: 0 (eq. 2.7 exactly) the expectations below fail:
# the robot takes the gap. A slow robot (1 m/s): at 10 cells/s it commits to the gap while the
# landscape is still forming (the wave comes through the gap first).
name: margin_wide_opening
world: {width: 40, height: 40, resolution: 1.0}
time: {dt: 0.05, max: 60}
obstacles:
  - {id: wall_west, rect: [0, 19.5, 19.5, 20.5]}
  - {id: wall_middle, rect: [21.5, 19.5, 26.5, 20.5]}
  - {id: wall_east, rect: [35.5, 19.5, 40, 20.5]}
targets:
  - {id: goal, at: [20, 35]}
robots:
  - {id: r1, radius: 0.2, start: [20, 5], target: goal, speed: 1, model: {name: shunting-margin}}
success: {reach: all, by: 60, max_collisions: 0}
expect:
  - {robot: r1, passes: [27.5, 19, 34.5, 21]}   # through the opening, clear of its sides
  - {robot: r1, avoids: [19, 18, 22.5, 22]}     # not through the gap
  - {robot: r1, clearance_above: 2.0}           # measured 2.63 m (margin: 0: 0.30 m, through the gap at 30.6 s)
