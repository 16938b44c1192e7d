# One 4 x 4 obstacle squarely on the straight line from the start region to the target:
# a robot heading straight for the target must drift around it.
target: [18.0, 18.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
seed: 2                               # a seed whose swarm meets the obstacle
obstacles:
  - {min: [8.0, 8.0], max: [12.0, 12.0]}
