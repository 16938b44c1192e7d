# Large: the scale world of issue 18 and of `./swarm-route bench`'s scale section. A 60 x 60
# world with 30 random 3 x 3 obstacles (placed from the run's seed, like the paper's four),
# robots starting in the lower-left 8 x 8 corner, the target at (55, 55). Run it with any
# number of robots: `./swarm-route simulate --scenario scenarios/scale/large.yaml --robots 100`.
world: {width: 60.0, height: 60.0}
target: [55.0, 55.0]
start_region: {min: [0.0, 0.0], max: [8.0, 8.0]}
robots: 100
random_obstacles: {count: 30, size: [3.0, 3.0]}
