# A narrow corridor: two 4-unit-thick blocks fill the world's width at y = 8 to 12 but for a
# corridor 0.8 units wide (x = 9.6 to 10.4). A robot of radius 0.15 has 0.5 units of room
# for its centre, so the swarm must pass in single file.
# Tests robot size (clearance of the walls by one radius, two radii between robots), the
# swept check along the corridor walls, and the swarm's queueing at the entrance.
target: [18.0, 18.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
obstacles:
  - {min: [0.0, 8.0], max: [9.6, 12.0]}
  - {min: [10.4, 8.0], max: [20.0, 12.0]}
