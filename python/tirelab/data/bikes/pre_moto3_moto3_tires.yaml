# The Pre-Moto3 on slicks of the Moto3 sizes (front 95/75 R17, rear 115/75
# R17: Dunlop's Moto3 allocation) in place of the 600-class sizes the base
# file fits. The frame and its points are the base's: the smaller wheels
# (radii 287.2 and 302.2 mm, 12.8 mm less each) sit the bike 12.8 mm lower and
# shorten the trail by 4.6 mm (71.5 mm).
base: pre_moto3
name: pre_moto3_moto3_tires
description: Pre-Moto3 prototype on Moto3-size slicks (95/75 R17, 115/75 R17), fork angle 19.8 deg, swingarm 506 mm
wheels:
  front:
    source: >-
      tire: the Moto3-size front slick; wheel with tire and discs 5.6 kg, the
      base's 7.5 kg less the lighter tire (1.2 kg) and rim (0.7 kg); spin
      inertia less the tire's difference at its mean radius, 0.28 kg*m^2, and
      diametral about half of it: assumptions
    tire: front_95_75_R17
    mass: 5.6 kg
    spin_inertia: 0.28 kg*m^2
    diametral_inertia: 0.15 kg*m^2
  rear:
    source: >-
      tire: the Moto3-size rear slick; wheel with tire, sprocket and disc
      6.5 kg, the base's 9.5 kg less the lighter tire (2.0 kg) and rim (1.0 kg);
      inertias in proportion: assumptions
    tire: rear_115_75_R17
    mass: 6.5 kg
    spin_inertia: 0.34 kg*m^2
    diametral_inertia: 0.19 kg*m^2
