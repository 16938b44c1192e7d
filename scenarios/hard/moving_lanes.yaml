# Moving obstacles among static walls (issue 34): three walls 0.5 thick across the world,
# each with one gap (x = 9-11.5, 5-7.5 and 13-15.5), and in the lane above each wall a
# rectangle sliding along it, end to end and back, at 0.8-1.0 units per iteration (the
# robots' own speed). The robots must pass each gap and cross each lane while a mover
# comes by; the walls leave no room to step aside but along the lane or back through the
# gap. No mover overlaps a wall: each lane is clear from edge to edge.
world: {width: 20.0, height: 20.0}
target: [18.0, 18.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
robots: 9
sensor_range: 2.0
obstacles:
  - {min: [0.0, 5.0], max: [9.0, 5.5]}
  - {min: [11.5, 5.0], max: [20.0, 5.5]}
  - {min: [0.0, 10.0], max: [5.0, 10.5]}
  - {min: [7.5, 10.0], max: [20.0, 10.5]}
  - {min: [0.0, 15.0], max: [13.0, 15.5]}
  - {min: [15.5, 15.0], max: [20.0, 15.5]}
moving_obstacles:
  - {min: [14.0, 6.5], max: [16.0, 8.0], velocity: [-1.0, 0.0]}    # the lane y = 5.5-10
  - {min: [2.0, 11.5], max: [3.5, 13.0], velocity: [0.8, 0.0]}     # the lane y = 10.5-15
  - {min: [8.0, 16.5], max: [10.0, 17.5], velocity: [0.9, 0.0]}    # the lane y = 15.5-20
max_iterations: 500
seed: 1
