# The paper's setup (Mulpuru & Kollu, section IV): a 20 x 20 space, 9 robots starting in the
# lower-left corner, four random 2 x 2 obstacles, inertia 1.0, correction factor 2.0,
# v_max = 1 unit (half the 2-unit sensor range), circular drift of 60 degrees.
world: {width: 20.0, height: 20.0}          # [units]
target: [18.0, 18.0]                         # [units]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}   # [units]
robots: 9
sensor_range: 2.0                            # [units]; v_max = 0.5 * sensor_range
random_obstacles: {count: 4, size: [2.0, 2.0]}   # [units]
pso: {inertia: 1.0, correction_factor: 2.0, velocity_clamp: norm}
drift: {enabled: true, angle_deg: 60.0}      # [deg]
max_iterations: 500                          # [iterations]
seed: 1
