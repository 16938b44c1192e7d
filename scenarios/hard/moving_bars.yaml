# Thin moving bars (issue 34): a bar 0.3 wide and 3.6 long sweeping sideways at 0.9 units per
# iteration, another lying across the diagonal and rising at 0.8, and a small square
# crossing against the swarm at (-0.7, -0.7), among three static blocks. A bar moves three
# times its own width in an iteration, so between two iterations it sweeps ground that
# neither of its positions at the iterations covers: only a check in continuous time sees
# a robot pass through it. No mover ever overlaps a static block.
world: {width: 20.0, height: 20.0}
target: [18.0, 18.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
robots: 9
sensor_range: 2.0
obstacles:
  - {min: [4.0, 10.0], max: [6.0, 12.0]}
  - {min: [11.0, 4.0], max: [13.0, 6.0]}
  - {min: [13.5, 10.0], max: [15.5, 11.5]}
moving_obstacles:
  - {min: [3.0, 6.2], max: [3.3, 9.8], velocity: [0.9, 0.0]}       # upright, sweeping east
  - {min: [7.0, 3.0], max: [11.0, 3.3], velocity: [0.0, 0.8]}      # lying, rising north
  - {min: [16.0, 16.0], max: [16.8, 16.8], velocity: [-0.7, -0.7]}  # against the swarm
max_iterations: 500
seed: 1
