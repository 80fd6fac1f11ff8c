# The source paper's Test II: the swingarm 506 against 526 mm, fork angle
# 19.8 deg, on path A (the tight line).
name: paper_test_2_swingarm
description: the paper's Test II, swingarm 506 and 526 mm on the tight line
base:
  maneuver: {kind: slalom, line: tight, cones: 30}
  weather: {T_air: 25 degC, T_track: 35 degC}
factors:
  bike: [pre_moto3, pre_moto3_swingarm_526]
