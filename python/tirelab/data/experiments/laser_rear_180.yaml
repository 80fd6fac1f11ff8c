# A laser heating test of the rear slick 180/55 ZR17 (the source paper's
# TRTLab procedure): a Gaussian beam heats a spot on the tread for a minute,
# a thermal camera records the tread around it and a second one the inner
# liner behind it, for two minutes in all. The measurement files beside
# this one are SYNTHETIC: made by scripts/make_laser_test.py from the shipped
# tire with its tread 12 % more conductive and 8 % less capacitive than the
# shipped values, and 0.15 K / 0.05 K of white camera noise.
name: laser_rear_180
source: >-
  synthetic test (scripts/make_laser_test.py); laser, optics and cameras
  representative of a lab set-up: a 0.1 W diode (the tread rises by about
  35 K), 2.5 mm 1/e^2 beam radius, tread absorptivity 0.92
  (carbon-black-filled rubber at near infrared)
temperature: 25 degC
laser:
  power: 0.1 W
  absorptivity: 0.92
  radius: 2.5 mm
  profile: gaussian
  start: 0 s
  stop: 60 s
duration: 120 s
faces:
  # still lab air on the tread; the liner inside the mounted, deflated tire
  outer: {convection: 8 W/(m^2*K), emissivity: 0.95}
  inner: {convection: 3 W/(m^2*K), emissivity: 0.95}
cameras:
  tread: {face: outer, file: laser_rear_180_tread.nc, max_radius: 12 mm}
  liner: {face: inner, file: laser_rear_180_liner.csv}
grid:
  half_width: 40 mm
  in_plane_cell: 0.5 mm
  in_plane_growth: 1.2
  surface_cell_depth: 0.05 mm
  depth_growth: 1.3
  max_cell_depth: 0.4 mm
  dt: 0.25 s
fit:
  starts: 1
  level: 0.95
  max_relative_uncertainty: 0.1
