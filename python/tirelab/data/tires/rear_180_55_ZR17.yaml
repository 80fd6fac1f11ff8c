# Racing-motorcycle rear slick, 180/55 ZR17 (the size of the thermoRIDE
# paper's Pre-Moto3 class). Quantities carry their units; every section says
# where its numbers come from. "Assumption" marks a representative value
# chosen by the tirelab team, to be replaced by a characterization
# (thermal properties: laser test, paper section 2.5; footprints: section 2.4).
name: rear_180_55_ZR17
description: Racing motorcycle rear slick 180/55 ZR17, medium compound
position: rear

geometry:
  source: >-
    section width, aspect ratio and rim diameter from the ETRTO size designation
    180/55 ZR17; crown radius assumption (near-circular racing profile, about half
    the section width); tread half angle assumption (tread covers 60 deg of lean)
  section_width: 180 mm
  aspect_ratio: 0.55
  rim_diameter: 17 in
  crown_radius: 90 mm
  tread_half_angle: 60 deg

materials:
  tread:
    source: >-
      assumption for a carbon-black-filled racing compound: density of filled SBR;
      c(T) rising with temperature and k(T) falling slightly, as in the TRTLab
      results (paper Fig. 5: tread conducts more than the inner liner, similar
      specific heat)
    density: 1150 kg/m^3
    specific_heat: {unit: J/(kg*K), temperature_unit: degC, points: [[0, 1350], [50, 1550], [100, 1750], [150, 1900]]}
    conductivity: {unit: W/(m*K), temperature_unit: degC, points: [[0, 0.31], [100, 0.28], [150, 0.27]]}
  belt:
    source: >-
      assumption: steel-cord/rubber composite, 15 % steel by volume; density and c
      mixed by mass; k through the thickness (across the cords) by Rayleigh's
      formula for parallel cylinders, k_m (1 + f)/(1 - f) with steel (50 W/(m K))
      far above the rubber (0.30): 0.41 W/(m K); along the cords the rule of
      mixtures, 7.8 W/(m K), 19 times more (the layer's conductivity_ratio)
    density: 2150 kg/m^3
    specific_heat: {unit: J/(kg*K), temperature_unit: degC, points: [[0, 900], [150, 1000]]}
    conductivity: {unit: W/(m*K), temperature_unit: degC, points: [[0, 0.41], [150, 0.41]]}
  plies:
    source: assumption for nylon/aramid cord in rubber (cord-rubber composite values)
    density: 1200 kg/m^3
    specific_heat: {unit: J/(kg*K), temperature_unit: degC, points: [[0, 1450], [150, 1750]]}
    conductivity: {unit: W/(m*K), temperature_unit: degC, points: [[0, 0.25], [150, 0.24]]}
  sidewall:
    source: >-
      assumption: sidewall rubber over the carcass plies (natural-rubber-rich
      compound, k 0.2-0.3 W/(m K) of cord-rubber composites; c and density of the
      tread rubber)
    density: 1150 kg/m^3
    specific_heat: {unit: J/(kg*K), temperature_unit: degC, points: [[0, 1350], [50, 1550], [100, 1750], [150, 1900]]}
    conductivity: {unit: W/(m*K), temperature_unit: degC, points: [[0, 0.26], [150, 0.24]]}
  liner:
    source: assumption for a halobutyl inner liner (lower k than the tread, similar c; paper Fig. 5)
    density: 1150 kg/m^3
    specific_heat: {unit: J/(kg*K), temperature_unit: degC, points: [[0, 1350], [50, 1550], [100, 1750], [150, 1900]]}
    conductivity: {unit: W/(m*K), temperature_unit: degC, points: [[0, 0.20], [150, 0.18]]}

# Six layers from the tread surface inwards (paper section 2.2). Thicknesses
# are an assumption for a racing slick (10 mm in all).
layers:
  # Three nodes in the surface millimetre: it follows slalom-rate flux changes
  # (penetration depth about 0.4 mm per second; docs/validation.md, grid convergence).
  tread_surface: {thickness: 1.0 mm, nodes: 3, material: tread}
  tread_core: {thickness: 3.0 mm, nodes: 3, material: tread}
  tread_base: {thickness: 2.0 mm, nodes: 2, material: tread}
  # A zero-degree steel belt (assumption): its cords run around the tire, so
  # it conducts along the circumference 19 times better than across them.
  belt: {thickness: 1.2 mm, nodes: 1, material: belt, conductivity_ratio: [1, 19]}
  plies: {thickness: 1.6 mm, nodes: 2, material: plies}
  inner_liner: {thickness: 1.2 mm, nodes: 1, material: liner}

ribs:
  count: 16

inflation:
  source: >-
    cold gauge pressure: assumption typical of racing rear slicks without warmers;
    inner air volume: geometric estimate from the section (180 mm x 99 mm, 0.75
    fill of the rectangle) times the mean circumference
  pressure: 1.9 bar
  set_temperature: 20 degC
  inner_air_volume: 19 L

window:
  source: assumption for a medium racing compound (tread core 80 to 110 degC)
  lower: 80 degC
  optimum: 95 degC
  upper: 110 degC

contact_patch:
  source: >-
    toroidal crown pressed by the deflection Fz/kz(p); kz = k0 + kp*p is an
    assumption giving 190 N/mm at 1.9 bar, within the range reported for 180/55
    rears (Cossalter, Motorcycle Dynamics, 2006, ch. 2)
  model: toroidal
  stiffness_at_zero_pressure: 38 N/mm
  stiffness_per_bar: 80 N/mm

heat_exchange:
  friction:
    source: >-
      assumption: rubber friction on asphalt is mostly hysteretic (Persson 2001),
      dissipated inside the rubber (taken as 60 %); the adhesive rest splits by
      thermal effusivity, tread 731 at 60 degC (the tread material below) vs asphalt
      1590 J/(m^2 K s^0.5), i.e. 31 % to the tire: 0.6 + 0.4 * 0.31 = 0.73
    share_to_tire: 0.73
  strain_energy_loss:
    source: >-
      rolling resistance f Fz times the rolling speed, all of it heat in the tire
      (the standard assumption); f of a motorcycle tire from Cossalter, Motorcycle
      Dynamics, 2nd ed. (2006), ch. 2, after J. Bradley, The Racing Motorcycle
      (1996): f = 0.0085 + 0.018/p + 1.59e-6 V^2/p below 165 km/h and
      f = 0.018/p + 2.91e-6 V^2/p above (p gauge in bar, V in km/h); the two do
      not meet at 165 km/h, so the high branch takes over between 150 and 180 km/h
      by a smoothstep (tirelab's choice). Where the loss goes: a passenger tire's
      is about 44 % tread, 26 % bead area and 30 % belt, sidewall, plies and liner
      (Tire Review); a racing tread loses 2-4 times more per cycle than carcass
      compounds (tan delta 0.3-0.5 against 0.05-0.15), so its share is taken
      higher (assumption): 60 % in the tread (by thickness), 25 % in belt, plies
      and liner, 15 % in the sidewalls and beads. Camber gain: assumption (no
      published motorcycle value; the Magic Formula's rolling-resistance moment
      grows as camber^2, Pacejka 2012, eq. 4.E70); loss factor and carcass
      stiffnesses of the tangential term: assumptions
    low_speed: {c0: 0.0085, c1: 0.018 bar, c2: 1.59e-6 bar*hour^2/km^2}
    high_speed: {c0: 0, c1: 0.018 bar, c2: 2.91e-6 bar*hour^2/km^2}
    blend: [150 km/h, 180 km/h]
    min_pressure: 0.5 bar
    camber_gain: 0.5
    loss_factor: 0.2
    stiffness_x: 150 N/mm
    stiffness_y: 100 N/mm
    layer_weights: {tread_surface: 0.10, tread_core: 0.30, tread_base: 0.20, belt: 0.10, plies: 0.10, inner_liner: 0.05}
    sidewall_share: 0.15
  road_conduction:
    source: >-
      the tread and the road as two semi-infinite bodies in contact for a passage
      t_c = L/v (Carslaw and Jaeger 1959, chapter 2): H_c = f 2 e_eff /
      sqrt(pi t_c), e_eff = e_t e_r / (e_t + e_r), so the exchange grows with the
      root of the speed (about 10,000 W/(m^2 K) in full contact for a 90 mm patch
      at 28 m/s); the tread's effusivity from its material at the skin's
      temperature, the road's of dense asphalt (k 1.2 W/(m K), 2300 kg/m^3, 920
      J/(kg K): 1590 J/(m^2 K s^0.5), the friction section's); f, the share of the
      patch in thermal contact with the road through its texture, is an assumption
      (0.3: the real contact of rubber on asphalt is a small part of the patch,
      the heat spreads to it through the rubber within the texture's
      millimetres)
    law: transient_contact
    transient_contact: {real_contact: 0.3, road_effusivity: 1590 J/(m^2*K*s^0.5)}
  outside_convection:
    source: >-
      cylinder of the tire diameter in cross flow at the rolling speed
      (Churchill and Bernstein 1977) blended with natural convection (Churchill and
      Chu 1975); scale 1 (no calibration)
    law: correlation
    scale: 1.0
  inside_convection:
    source: >-
      assumption: natural convection at rest (5 W/(m^2 K)), forced by the rotating
      cavity flow, scaling as Re^0.8, 40 W/(m^2 K) at 30 m/s
    h0: 5 W/(m^2*K)
    h_ref: 40 W/(m^2*K)
    v_ref: 30 m/s
    exponent: 0.8
  radiation:
    source: >-
      rubber 0.95 in the 8-14 um band (Raytek, now Fluke Process Instruments, emissivity
      table for non-metals; IR thermometer makers give 0.92-0.95 for black rubber);
      road view factor 1/2: a long cylinder standing on a plane sees it with F = 1/2
      (crossed strings), and a vertical face (the sidewall) sees the ground as half
      its hemisphere; the rest of the view taken at the air's temperature
      (assumption: a clear sky is colder)
    emissivity: 0.95
    road_view_factor: 0.5

# The heat paths beyond the tread band (docs/physics.md, section 20): the two
# sidewalls, the bead seats and the rim, which cool the inner air.
wheel:
  sidewall:
    source: >-
      meridian length: the band's edge (the crown arc's end, 270 mm from the axle)
      to the bead seat (8.5 in), 54 mm radially, plus the bulge of the section
      (assumption, 60 mm); thickness 4 mm (assumption, 3-5 mm for sport and race
      radials); 24 cells (2.5 mm) resolve the fin's decay length, about 4 mm
      (docs/validation.md, the sidewall as a fin)
    length: 60 mm
    thickness: 4 mm
    nodes: 24
    material: sidewall
  rim:
    source: >-
      a 5.50 x 17 forged aluminium race wheel (assumption: 4.3 kg, the range of
      forged aluminium rears, about 4 to 5 kg); 6061-T6, c = 896 J/(kg K)
      (ASM Handbook); the rim well 5.5 in wide between the beads; outside area:
      barrel, spokes and hub faces (assumption, 0.25 m^2); outside convection: a
      disc of the bead-seat radius rotating at the wheel's spin (Cobb and
      Saunders 1956), blended with natural convection; cavity side: the liner's
      law (a Rayleigh-Benard estimate in the rotating frame, Nu = 0.069 Ra^(1/3)
      Pr^0.074 with the centripetal acceleration as gravity, Globe and Dropkin
      1959, gives 52 W/(m^2 K) at 30 m/s and 8 at rest for 20 K across the
      cavity: the same on both walls); bead seat: 20 mm wide, 100 W/(m^2 K)
      (assumption: the interface of rubber on aluminium, about 500-2000
      W/(m^2 K), in series with 2-4 mm of bead rubber); no brake heat (floating
      discs on carriers: assumption)
    mass: 4.3 kg
    specific_heat: 896 J/(kg*K)
    width: 5.5 in
    outside_area: 0.25 m^2
    outside_convection:
      source: a disc rotating in still air, Cobb and Saunders, Proc. R. Soc. A 236 (1956); no calibration
      law: rotating_disc
      scale: 1.0
    cavity_convection:
      source: the inner liner's law (heat_exchange.inside_convection)
      h0: 5 W/(m^2*K)
      h_ref: 40 W/(m^2*K)
      v_ref: 30 m/s
      exponent: 0.8
    bead_contact_conductance: 100 W/(m^2*K)
    bead_seat_width: 20 mm
    brake_share: 0

# Tire mechanics (issue 3): the Magic Formula set, the brush model and the
# compound's grip against temperature.
mechanics:
  source: Magic Formula set rear_180_55_ZR17.tir (its header names its sources)
  magic_formula: rear_180_55_ZR17.tir
  grip:
    source: >-
      assumption for a medium racing compound: grip factor on mu peaking at the
      optimum of the window (95 degC, tread core), 20 % lower cold and 15 % lower
      overheated, the shape of the mu(T) curves of filled rubbers (Persson 2001,
      friction against temperature at fixed sliding speed)
    layer: tread_core
    law: table
    temperature_unit: degC
    points: [[0, 0.72], [20, 0.80], [60, 0.92], [95, 1.00], [130, 0.93], [170, 0.85]]
  brush:
    source: >-
      stiffness from the tire's Magic Formula set: at each step the bristle
      stiffnesses are scaled, and the camber spin factor set, so that the brush's
      slip, cornering and camber stiffnesses on the patch it is given (the thermal
      model's contact patch, shared) are those of the .tir at that load, pressure
      and camber (docs/physics.md, section 10); the bristle laws below give their
      shape only: a Maxwell arm as stiff as the equilibrium spring with 1 ms
      relaxation time (assumption, tread rubber storage modulus doubling from low
      to high frequency); friction law of the form of Sharma et al. (2019) with mu
      values of a racing slick on dry asphalt (assumption); vertical stiffness of a
      6 mm tread of E = 5 MPa (assumption); texture: dense asphalt MPD 0.8 mm
      (assumption)
    stiffness_from: magic_formula
    bristles: 100
    rows: 1
    longitudinal: {k1: 3.6e7 N/m^3, k2: 3.6e7 N/m^3, eta: 3.6e4 N*s/m^3}
    lateral: {k1: 3.6e7 N/m^3, k2: 3.6e7 N/m^3, eta: 3.6e4 N*s/m^3}
    friction_x: {mu_static: 1.6, mu_coulomb: 1.1, v_stribeck: 3 m/s}
    friction_y: {mu_static: 1.55, mu_coulomb: 1.05, v_stribeck: 3 m/s}
    pressure_exponent: 2
    vertical: {k1: 8.0e8 N/m^3, k2: 8.0e8 N/m^3, eta: 1.0e5 N*s/m^3}
