# The benchmark bicycle of Meijaard, Papadopoulos, Ruina and Schwab (2007),
# "Linearized dynamics equations for the balance and steer of a bicycle: a
# benchmark and review", Proc. R. Soc. A 463:1955-1982, Table 1: rigid, with
# knife-edge wheels that roll without slipping and the rider fixed to the rear
# frame. Its eigenvalues (Table 2) check the multibody model
# (tests/verification/test_benchmark_bicycle.py).
#
# The paper's axes are x forward, y right, z down; these are x forward, y left,
# z up: heights change sign, and so does the xz entry of each inertia tensor.
# Frame points are from the rear contact point (the rear axle is the pivot of
# this rigid bike's zero-length swingarm).
name: meijaard_benchmark
description: Meijaard et al. (2007) benchmark bicycle, rigid, knife-edge wheels, rider fixed
model: benchmark

geometry:
  source: >-
    Meijaard et al. (2007) Table 1: wheelbase w = 1.02 m, trail c = 0.08 m,
    steer axis tilt lambda = pi/10 (18 deg). Entered here as the point where
    the steering axis meets the ground, w + c ahead of the rear contact, and
    the fork offset that gives that trail, rF sin(lambda) - c cos(lambda)
    (derived, to 12 digits); wheelbase and trail are derived back from them.
  caster_angle: 18 deg
  fork_offset: 32.0714267276193 mm
  steering_axis_point: [1.1 m, 0 m]
  swingarm_length: 0 m
  pivot_height: 0.3 m

wheels:
  rear:
    source: Meijaard et al. (2007) Table 1, rear wheel R
    knife_edge: {radius: 0.3 m}
    mass: 2 kg
    spin_inertia: 0.12 kg*m^2
    diametral_inertia: 0.0603 kg*m^2
  front:
    source: Meijaard et al. (2007) Table 1, front wheel F
    knife_edge: {radius: 0.35 m}
    mass: 3 kg
    spin_inertia: 0.28 kg*m^2
    diametral_inertia: 0.1405 kg*m^2

bodies:
  rear_frame:
    source: Meijaard et al. (2007) Table 1, rear body and frame assembly B (rider included)
    mass: 85 kg
    com: [0.3 m, 0.9 m]
    inertia: {xx: 9.2 kg*m^2, yy: 11 kg*m^2, zz: 2.8 kg*m^2, xz: -2.4 kg*m^2}
  steering:
    source: >-
      Meijaard et al. (2007) Table 1, front handlebar and fork assembly H
      (five-digit values), at (0.9, 0.7) m with the tensor [[0.05892, 0,
      0.00756], [0, 0.06, 0], [0.00756, 0, 0.00708]] kg*m^2 in these axes,
      turned into the steering axes (z up the steering axis, x forward
      across it, from where the axis meets the ground); derived, to 15 digits
    mass: 4 kg
    com: [26.1005928034324 mm, 727.542960281597 mm]
    inertia: {xx: 0.0584133770015297 kg*m^2, yy: 0.06 kg*m^2, zz: 0.00758662299847026 kg*m^2,
              xz: -0.0091192252619463 kg*m^2}
