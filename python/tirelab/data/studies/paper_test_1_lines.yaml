# The source paper's Test I: the same slalom on path A (tighter) and path
# B (wider), fork angle 19.8 deg, swingarm 506 mm (docs/validation.md, the
# source paper side by side; the lines: docs/physics.md, section 18).
name: paper_test_1_lines
description: the paper's Test I, the slalom on path A (tight) and path B (wide)
base:
  bike: pre_moto3
  maneuver: {kind: slalom, cones: 30}
  weather: {T_air: 25 degC, T_track: 35 degC}
factors:
  maneuver.line: [tight, wide]
