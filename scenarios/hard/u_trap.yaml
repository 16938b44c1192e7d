# A U-shaped trap facing the start: the robots start on the left at mid-height and the
# target lies straight ahead to the right, behind the U's closed back. The U (three bars,
# 6 units tall and 6 deep) opens towards the start, so the straight route runs into it.
# Tests the stagnation escape: at the back of the U every drift leads back in; only following
# the known bars out of the mouth and around the U reaches the target.
target: [18.0, 10.0]
start_region: {min: [0.0, 9.0], max: [2.0, 11.0]}
obstacles:
  - {min: [8.0, 13.0], max: [14.0, 13.6]}
  - {min: [8.0, 6.4], max: [14.0, 7.0]}
  - {min: [13.4, 7.0], max: [14.0, 13.0]}
