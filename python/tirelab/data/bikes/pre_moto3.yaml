# The Pre-Moto3 prototype of the source paper ("Optimizing racing motorcycle
# setup through thermal tire modeling", the moto-student bike tested there),
# in the setup its tests start from: fork angle 19.8 deg, swingarm 506 mm.
# The paper gives only Table 1 (wheelbase 1290 +- 77 mm, fork offset 30 mm,
# swingarm 513 +- 7 mm, fork angle 22 +- 2 deg, mass 110 kg); every other
# number is an assumption for a bike of this class, said where it stands.
# Points [x, z] are from the ground below the swingarm pivot, x forward, z up,
# at the reference position (upright, on the road, each suspension at its
# reference stroke); the steering, fork lowers and swingarm in their own axes
# (vehicle/bike.py, Bodies); inertias about each body's centre of mass.
name: pre_moto3
description: Pre-Moto3 prototype of the source paper, fork angle 19.8 deg, swingarm 506 mm
model: full

geometry:
  source: >-
    caster (fork) angle 19.8 deg and swingarm 506 mm: the paper's starting
    setup; fork offset 30 mm: paper Table 1; pivot height 400 mm: assumption;
    steering axis point (headstock centre) 850 mm up: assumption, and 562 mm
    ahead of the pivot, chosen so that this setup's wheelbase is Table 1's
    nominal 1290 mm (it comes out 1290.7 mm with the shipped tires).
  caster_angle: 19.8 deg
  fork_offset: 30 mm
  steering_axis_point: [562 mm, 850 mm]
  swingarm_length: 506 mm
  pivot_height: 400 mm

wheels:
  front:
    source: >-
      tire: the shipped front slick (a 600-class size, larger than a Moto3's);
      17 in wheel with tire and discs 7.5 kg, inertias: assumptions
    tire: front_120_70_ZR17
    mass: 7.5 kg
    spin_inertia: 0.40 kg*m^2
    diametral_inertia: 0.22 kg*m^2
  rear:
    source: >-
      tire: the shipped rear slick (a 600-class size); wheel with tire,
      sprocket and disc 9.5 kg, inertias: assumptions
    tire: rear_180_55_ZR17
    mass: 9.5 kg
    spin_inertia: 0.55 kg*m^2
    diametral_inertia: 0.30 kg*m^2

bodies:
  rear_frame:
    source: >-
      frame, engine, tank and bodywork: the paper's 110 kg less the other
      bodies (75 kg); centre of mass and inertias: assumptions (a 1.0 x 0.3 x
      0.6 m box, tilted)
    mass: 75 kg
    com: [200 mm, 500 mm]
    inertia: {xx: 2.8 kg*m^2, yy: 8.5 kg*m^2, zz: 6.8 kg*m^2, xz: -0.5 kg*m^2}
  steering:
    source: >-
      handlebars, triple clamps, fork tubes and springs: assumption 9.5 kg, its
      centre of mass 164 mm down the steering axis from the headstock centre
      and 13 mm ahead of it; inertias: assumptions (in the steering axes)
    mass: 9.5 kg
    com: [13 mm, -164 mm]
    inertia: {xx: 0.6 kg*m^2, yy: 0.5 kg*m^2, zz: 0.15 kg*m^2}
  fork_lowers:
    source: >-
      fork sliders, axle and front calipers (unsprung): assumption 3.5 kg, its
      centre of mass on the fork 100 mm above the front axle
    mass: 3.5 kg
    com: [0 mm, 100 mm]
    inertia: {xx: 0.045 kg*m^2, yy: 0.04 kg*m^2, zz: 0.008 kg*m^2}
  swingarm:
    source: assumption, 5 kg at mid-length (of the 506 mm setup)
    mass: 5 kg
    com: [-253 mm, 0 mm]
    inertia: {xx: 0.05 kg*m^2, yy: 0.12 kg*m^2, zz: 0.16 kg*m^2}

rider:
  source: >-
    assumption: a 65 kg rider in a racing crouch (the paper does not give the
    rider). The upper body (trunk, head and arms: 38 kg, near the 60 % of
    de Leva's 1996 segment tables) leans on a hinge at the hip, held by the
    trunk's muscles (stiffness and damping: assumptions, a 3.4 Hz mode about
    0.7 of critical damping); the legs and pelvis stay with the frame
  mass: 65 kg
  com: [80 mm, 850 mm]
  inertia: {xx: 4.0 kg*m^2, yy: 4.5 kg*m^2, zz: 1.5 kg*m^2, xz: -1.0 kg*m^2}
  upper_body:
    mass: 38 kg
    com: [150 mm, 930 mm]
    inertia: {xx: 1.0 kg*m^2, yy: 1.2 kg*m^2, zz: 0.6 kg*m^2, xz: -0.2 kg*m^2}
    hip: [-40 mm, 800 mm]
    stiffness: 800 N*m/rad
    damping: 50 N*m*s/rad

suspension:
  front:
    source: >-
      upside-down telescopic fork (the paper): two 8 N/mm springs, 110 mm
      travel and damping: assumptions; reference stroke 35 mm (static sag,
      assumption), the preload set so that the bike with its rider sits there
      (the fork carries about 730 N along its axis)
    rate: 16 N/mm
    preload: 170 N
    damping: 1500 N*s/m
    travel: 110 mm
    reference_stroke: 35 mm
  rear:
    source: >-
      progressive linkage (the paper), taken here at a constant ratio 2.2
      (wheel over shock travel): assumption; shock spring 60 N/mm, 120 mm of
      wheel travel and damping: assumptions; reference stroke 30 mm (static
      sag), the preload set so that the bike with its rider sits there (about
      720 N at the wheel)
    rate: 60 N/mm
    preload: 750 N
    damping: 7000 N*s/m
    linkage_ratio: 2.2
    travel: 120 mm
    reference_stroke: 30 mm

drive:
  source: >-
    520 chain, 14/45 sprockets (pitch radii 35.7 and 113.8 mm), gearbox
    sprocket 70 mm ahead of and 10 mm above the pivot, 600 N*m at the wheel:
    assumptions for a Moto3-class single
  gearbox_sprocket_centre: [70 mm, 410 mm]
  gearbox_sprocket_radius: 35.7 mm
  rear_sprocket_radius: 113.8 mm
  max_wheel_torque: 600 N*m

brakes:
  source: assumption, 75 % on the front, 900 N*m at the front wheel at most
  front_share: 0.75
  max_wheel_torque: 900 N*m

aero:
  source: assumption, a tucked Moto3-class rider and fairing
  drag_area: 0.30 m^2
  lift_area: 0 m^2
  centre_of_pressure: [300 mm, 700 mm]
