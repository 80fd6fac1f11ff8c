# The source paper's test III: the fork (caster) angle from 19.8 to 24.8 deg,
# swingarm 506 mm. The steering axis turns about its point on the frame.
base: pre_moto3
name: pre_moto3_fork_24.8
description: Pre-Moto3 prototype, fork angle 24.8 deg, swingarm 506 mm
geometry:
  source: the source paper's test III (fork angle 24.8 deg); the rest as pre_moto3
  caster_angle: 24.8 deg
