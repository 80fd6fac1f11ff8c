# The Pre-Moto3 on slicks of the Moto3 sizes (front 95/75 R17, rear 115/75
# R17: Dunlop's Moto3 allocation) in place of the 600-class sizes the base
# file fits. The frame and its points are the base's, at the same heights:
# the smaller wheels (radii 287.2 and 302.2 mm, 12.8 mm less each) are
# reached with the fork 13.5 mm longer from the steering-axis point (609.0
# against 595.5 mm: the tubes slid down in the clamps) and the swingarm
# angled down more, as a team keeps the ride height on smaller tires; the
# trail is 4.6 mm shorter (71.5 mm).
base: pre_moto3
name: pre_moto3_moto3_tires
description: Pre-Moto3 prototype on Moto3-size slicks (95/75 R17, 115/75 R17), fork angle 19.8 deg, swingarm 506 mm
wheels:
  front:
    source: >-
      tire: the Moto3-size front slick; wheel with tire, rim and discs 6.9 kg:
      the tire's 3.3 kg (its .tir), the rim's 2.6 kg (its YAML) and 1.0 kg of
      discs and hub parts (assumption); spin inertia the parts' m k^2 (tire
      0.255 m, rim 0.17 m, discs 0.1 m): 0.30 kg*m^2, diametral a little over
      half of it: assumptions
    tire: front_95_75_R17
    mass: 6.9 kg
    spin_inertia: 0.30 kg*m^2
    diametral_inertia: 0.17 kg*m^2
  rear:
    source: >-
      tire: the Moto3-size rear slick; wheel with tire, rim, sprocket and disc
      9.0 kg: the tire's 4.5 kg, the rim's 3.3 kg and 1.2 kg of disc, sprocket
      and carrier (assumption); spin inertia the parts' m k^2 (tire 0.27 m,
      rim 0.17 m, the rest 0.1 m): 0.43 kg*m^2, diametral a little over half:
      assumptions
    tire: rear_115_75_R17
    mass: 9.0 kg
    spin_inertia: 0.43 kg*m^2
    diametral_inertia: 0.24 kg*m^2
