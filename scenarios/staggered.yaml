# Three explicit obstacles staggered along the diagonal, plus the paper's parameters.
obstacles:
  - {min: [4.0, 5.0], max: [6.0, 7.0]}
  - {min: [9.0, 8.0], max: [11.0, 11.0]}
  - {min: [13.0, 14.0], max: [16.0, 15.5]}
drift: {angle_deg: 90.0}
