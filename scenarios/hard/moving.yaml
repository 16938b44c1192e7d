# Moving obstacles (issue 9): four rectangles cross the diagonal from the start region to the
# target at 0.3-0.6 units per iteration, bouncing off the world's edges, among three static
# ones. Robots know a moving obstacle only where they (or another robot) last saw it; the
# safe profile predicts where it will be one step ahead. Ground-truth violations count
# against where each obstacle really is at each iteration. Tests motion prediction and
# evasion: a robot must also step out of the way of an obstacle that comes at it.
world: {width: 20.0, height: 20.0}
target: [18.0, 18.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
robots: 9
sensor_range: 2.0
obstacles:
  - {min: [4.0, 9.0], max: [6.0, 11.0]}
  - {min: [12.0, 5.0], max: [14.0, 7.0]}
  - {min: [9.0, 14.0], max: [11.0, 16.0]}
moving_obstacles:
  - {min: [2.0, 5.0], max: [4.0, 6.5], velocity: [0.5, 0.0]}      # sweeps across y = 5-6.5
  - {min: [8.0, 2.0], max: [9.5, 4.0], velocity: [0.0, 0.4]}      # climbs along x = 8-9.5
  - {min: [14.0, 10.0], max: [16.0, 11.5], velocity: [-0.6, 0.3]} # diagonal, against the swarm
  - {min: [10.0, 12.0], max: [11.5, 13.0], velocity: [0.3, -0.5]}
max_iterations: 500
seed: 1
