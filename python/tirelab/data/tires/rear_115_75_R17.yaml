# Racing-motorcycle rear slick in the Moto3 size, 115/75 R17 (Dunlop's Moto3
# rear: "Dunlop Catalunya preview: Moto2 & Moto3", Vroom Magazine, 6 June
# 2014, tyre allocation). The same compounds, layers and heat-exchange laws
# as the 600-class rear_180_55_ZR17; what the size changes is changed here,
# each by the rule its source names.
base: rear_180_55_ZR17
name: rear_115_75_R17
description: Racing motorcycle rear slick 115/75 R17 (Moto3 size), medium compound
position: rear

geometry:
  source: >-
    section width, aspect ratio and rim diameter from the size designation
    115/75 R17 (Dunlop's Moto3 rear); crown radius assumption (about half the
    section width, as the 600-class rear); tread half angle as it
  section_width: 115 mm
  aspect_ratio: 0.75
  rim_diameter: 17 in
  crown_radius: 57.5 mm
  tread_half_angle: 60 deg

inflation:
  source: >-
    cold gauge pressure as the 600-class rear (assumption); inner air volume:
    geometric estimate from the section (115 mm x 86 mm, 0.75 fill of the
    rectangle) times the mean circumference (1.63 m)
  pressure: 1.9 bar
  set_temperature: 20 degC
  inner_air_volume: 12 L

contact_patch:
  source: >-
    toroidal crown; kz = k0 + kp*p of the 600-class rear scaled by
    sqrt(R0 rho) (0.783): a pressurized torus pressed flat by d carries p
    times its patch, 2 pi sqrt(R0 rho) d; 150 N/mm at 1.9 bar
  model: toroidal
  stiffness_at_zero_pressure: 30 N/mm
  stiffness_per_bar: 63 N/mm

wheel:
  sidewall:
    source: >-
      the band's edge (the crown arc's end, 273 mm from the axle) to the bead
      seat (8.5 in), 58 mm radially, plus the bulge of the section (assumption,
      62 mm); thickness 4 mm (assumption, as the 600-class rear)
    length: 62 mm
  rim:
    source: >-
      a 3.50 x 17 forged aluminium race wheel (assumption: 3.3 kg, as the
      600-class front's 3.50 x 17); the rim well 3.5 in wide; outside area
      assumption 0.19 m^2; the rest as the 600-class rear's
    mass: 3.3 kg
    width: 3.5 in
    outside_area: 0.19 m^2

mechanics:
  source: >-
    Magic Formula set rear_115_75_R17.tir (the 600-class rear's with this
    size's dimensions and vertical stiffness; its header says so); grip and
    brush as the 600-class rear
  magic_formula: rear_115_75_R17.tir
