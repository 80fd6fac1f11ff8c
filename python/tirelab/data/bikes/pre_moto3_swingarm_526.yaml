# The source paper's test II: the swingarm from 506 to 526 mm, fork angle
# 19.8 deg. The pivot stays on the frame; the rear axle moves back.
base: pre_moto3
name: pre_moto3_swingarm_526
description: Pre-Moto3 prototype, fork angle 19.8 deg, swingarm 526 mm
geometry:
  source: the source paper's test II (swingarm 526 mm); the rest as pre_moto3
  swingarm_length: 526 mm
