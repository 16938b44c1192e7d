# Clutter: 17 rectangles of mixed sizes (thin bars, squares, blocks) crowding the diagonal
# from the start region to the target, with passages 0.7 to 2 units wide between them.
# Tests local avoidance under many obstacles sensed at once: swept check, drift fallback
# and clearance by the robot radius in tight gaps.
target: [18.0, 18.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
obstacles:
  - {min: [3.5, 3.0], max: [5.5, 4.0]}
  - {min: [2.5, 5.0], max: [3.5, 7.0]}
  - {min: [6.0, 4.8], max: [7.0, 5.8]}
  - {min: [4.5, 6.8], max: [6.5, 7.6]}
  - {min: [7.8, 6.8], max: [9.8, 8.8]}
  - {min: [10.6, 7.8], max: [11.4, 10.3]}
  - {min: [8.0, 9.8], max: [9.8, 11.0]}
  - {min: [12.1, 10.6], max: [14.6, 11.4]}
  - {min: [10.6, 12.3], max: [12.0, 13.5]}
  - {min: [13.2, 12.4], max: [14.0, 14.8]}
  - {min: [14.8, 13.6], max: [16.8, 14.4]}
  - {min: [14.6, 15.4], max: [15.6, 16.6]}
  - {min: [15.5, 10.5], max: [16.7, 12.6]}
  - {min: [6.0, 11.8], max: [7.5, 13.8]}
  - {min: [12.4, 5.4], max: [14.4, 7.4]}
  - {min: [16.3, 15.9], max: [16.7, 16.5]}
  - {min: [3.0, 11.8], max: [5.0, 12.4]}
