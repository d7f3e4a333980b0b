# A point robot catches a target that moves along a route (thesis ch. 2: the landscape
# follows the target; no prediction). The target crosses the far side of the room once.
name: moving-target
world: {width: 10, height: 6, resolution: 0.25}
time: {dt: 0.05, max: 60}
targets:
  - {id: runner, at: [8.0, 1.0], path: [[8.0, 5.0]], speed: 0.3}
robots:
  - {id: r1, radius: 0.25, start: [1.0, 3.0], target: runner, speed: 1.0}
