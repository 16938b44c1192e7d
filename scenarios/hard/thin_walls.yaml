# Long thin walls: three walls 0.2 units thick and 6.5 to 10 units long, each crossed by the
# straight route near the middle of its long side, where every corner is farther than the
# sensor range (2 units) away. The paper's drift circles about a corner that far away, so
# its chord is several units long and cuts through the wall.
# Tests the swept check and the drift fallback (no move longer than v_max).
target: [18.0, 18.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
obstacles:
  - {min: [1.0, 5.9], max: [11.0, 6.1]}
  - {min: [7.0, 11.9], max: [17.0, 12.1]}
  - {min: [15.4, 13.0], max: [15.6, 19.5]}
