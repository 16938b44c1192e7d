# A long wall with one gap: a 0.6-unit-thick wall across the whole world at y = 9.6 to 10.2,
# open only between x = 3.0 and 4.2, far to the left of the straight line to the target.
# Tests the stagnation escape: pressed against the wall's middle no step makes progress, and
# the way out leads 6 units back along the wall to the gap before it reaches the target.
target: [18.0, 18.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
obstacles:
  - {min: [0.0, 9.6], max: [3.0, 10.2]}
  - {min: [4.2, 9.6], max: [20.0, 10.2]}
