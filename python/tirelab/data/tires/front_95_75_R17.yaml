# Racing-motorcycle front slick in the Moto3 size, 95/75 R17 (Dunlop's Moto3
# front: "Dunlop Catalunya preview: Moto2 & Moto3", Vroom Magazine, 6 June
# 2014, tyre allocation). The same compounds, layers and heat-exchange laws
# as the 600-class front_120_70_ZR17; what the size changes is changed here,
# each by the rule its source names.
base: front_120_70_ZR17
name: front_95_75_R17
description: Racing motorcycle front slick 95/75 R17 (Moto3 size), medium compound
position: front

geometry:
  source: >-
    section width, aspect ratio and rim diameter from the size designation
    95/75 R17 (Dunlop's Moto3 front); crown radius assumption (about half the
    section width, as the 600-class front); tread half angle as it
  section_width: 95 mm
  aspect_ratio: 0.75
  rim_diameter: 17 in
  crown_radius: 47.5 mm
  tread_half_angle: 60 deg

inflation:
  source: >-
    cold gauge pressure as the 600-class front (assumption); inner air volume:
    geometric estimate from the section (95 mm x 71 mm, 0.75 fill) times the
    mean circumference (1.58 m)
  pressure: 2.1 bar
  set_temperature: 20 degC
  inner_air_volume: 8 L

contact_patch:
  source: >-
    toroidal crown; kz = k0 + kp*p of the 600-class front scaled by
    sqrt(R0 rho) (0.871), as the Moto3 rear's; 163 N/mm at 2.1 bar
  model: toroidal
  stiffness_at_zero_pressure: 35 N/mm
  stiffness_per_bar: 61 N/mm

wheel:
  sidewall:
    source: >-
      the band's edge (263 mm from the axle) to the bead seat (8.5 in), 48 mm
      radially, plus the bulge (assumption, 52 mm); thickness 4 mm (assumption)
    length: 52 mm
  rim:
    source: >-
      a 2.50 x 17 forged aluminium race wheel (assumption: 2.6 kg); the rim well
      2.5 in wide; outside area assumption 0.16 m^2; the rest as the 600-class
      front's
    mass: 2.6 kg
    width: 2.5 in
    outside_area: 0.16 m^2

mechanics:
  source: >-
    Magic Formula set front_95_75_R17.tir (the 600-class front's with this
    size's dimensions and vertical stiffness; its header says so); grip and
    brush as the 600-class front
  magic_formula: front_95_75_R17.tir
