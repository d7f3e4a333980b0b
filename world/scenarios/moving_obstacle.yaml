# A point robot crosses a room while a 1 m box sweeps back and forth across its way at half
# the robot's speed: the robot swerves around it (the box is a moving obstacle in its
# lattice, received over binn/world/obstacles every tick). At the robot's own speed the box
# herds it: the robot shadows the box up and down in front of it and never crosses (the
# landscape has no notion of the box's future).
name: moving-obstacle
world: {width: 10, height: 6, resolution: 0.25}
time: {dt: 0.05, max: 60}
obstacles:
  - {id: sweeper, rect: [4.5, 0.3, 5.5, 1.3], path: [[5.0, 5.2]], speed: 0.5, mode: back-and-forth}
targets:
  - {id: east, at: [9.0, 3.0]}
robots:
  - {id: r1, radius: 0.25, start: [1.0, 3.0], target: east, speed: 1.0}
