# Fast moving obstacles (issue 34): five rectangles at 0.9-1.0 units per iteration, as fast
# as the robots themselves, in five headings (east, south, north-east, north-west,
# east-south-east), bouncing off the world's edges, among two static blocks. An obstacle as
# fast as a robot cannot be outrun along its heading, only sidestepped; one that closes in
# at up to 2 units per iteration is seen a step before it arrives. Ground truth counts in
# continuous time: a step meeting an obstacle on the way is a contact, wherever both end.
world: {width: 20.0, height: 20.0}
target: [18.0, 18.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
robots: 9
sensor_range: 2.0
obstacles:
  - {min: [6.0, 12.0], max: [8.0, 14.0]}
  - {min: [13.0, 4.0], max: [15.0, 6.0]}
moving_obstacles:
  - {min: [1.0, 7.0], max: [3.0, 8.5], velocity: [1.0, 0.0]}       # east along y = 7-8.5
  - {min: [10.0, 14.0], max: [11.5, 16.0], velocity: [0.0, -1.0]}  # south along x = 10-11.5
  - {min: [4.0, 3.0], max: [5.5, 4.5], velocity: [0.7, 0.7]}       # north-east, the diagonal
  - {min: [15.0, 8.0], max: [17.0, 9.0], velocity: [-0.6, 0.8]}    # north-west, across it
  - {min: [3.0, 15.5], max: [4.0, 16.5], velocity: [0.95, -0.3]}   # a small fast one
max_iterations: 500
seed: 1
