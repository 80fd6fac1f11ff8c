# tirelab's own role names, in tirelab's signs: for logs exported from a
# simulation or converted by hand (a column per role, units in the header).
name: tirelab
description: columns named as tirelab's roles, in tirelab's signs
source: tirelab's roles (python/tirelab/loggers/profiles.py, ROLES)
channels:
  speed: [speed]
  lean: [lean]
  lateral_acceleration: [lateral_acceleration, ay]
  longitudinal_acceleration: [longitudinal_acceleration, ax]
  yaw_rate: [yaw_rate]
  wheel_speed_front: [wheel_speed_front]
  wheel_speed_rear: [wheel_speed_rear]
  throttle: [throttle]
  brake_pressure_front: [brake_pressure_front]
  brake_pressure_rear: [brake_pressure_rear]
  latitude: [latitude]
  longitude: [longitude]
  T_air: [T_air]
  T_track: [T_track]
