# The source paper's Test III: the fork (caster) angle 19.8 against 24.8
# deg, swingarm 506 mm, on path A (the tight line).
name: paper_test_3_fork
description: the paper's Test III, fork angle 19.8 and 24.8 deg on the tight line
base:
  maneuver: {kind: slalom, line: tight, cones: 30}
  weather: {T_air: 25 degC, T_track: 35 degC}
factors:
  bike: [pre_moto3, pre_moto3_fork_24.8]
