# MoTeC loggers (ADL, C1xx, M1 ...): i2 CSV exports and .ld files. The
# first name found is taken, ignoring case, spaces and underscores.
name: motec
description: MoTeC i2 CSV exports and .ld files
source: >-
  channel names of MoTeC's default i2 workspaces as third-party exports show
  them (Ground Speed, G Force Lat/Long, GPS Latitude/Longitude); lean and yaw
  rate names an assumption. MoTeC publishes no sign convention: tirelab's
  (lean positive right, lateral acceleration and yaw rate positive turning
  left) is assumed; the sign check names any channel that disagrees.
channels:
  speed:
    names: [Ground Speed, Corr Speed, GPS Speed, Vehicle Speed, Speed]
  lean:
    names: [Lean Angle, Bike Lean Angle, Roll Angle, Roll]
  lateral_acceleration:
    names: [G Force Lat, GPS Lat Accel, Lateral G, G_LAT]
  longitudinal_acceleration:
    names: [G Force Long, GPS Long Accel, Longitudinal G, G_LON]
  yaw_rate:
    names: [Gyro Yaw Velocity, Yaw Rate, GPS Yaw Rate]
  wheel_speed_front:
    names: [Wheel Speed Front, Front Wheel Speed, Wheel Speed FL]
  wheel_speed_rear:
    names: [Wheel Speed Rear, Rear Wheel Speed, Drive Speed]
  throttle:
    names: [Throttle Pos, Throttle Position, TPS]
  brake_pressure_front:
    names: [Brake Pres Front, Brake Pressure Front]
  brake_pressure_rear:
    names: [Brake Pres Rear, Brake Pressure Rear]
  latitude:
    names: [GPS Latitude]
  longitude:
    names: [GPS Longitude]
  T_air:
    names: [Air Temp, Ambient Temp, Air Temperature]
  T_track:
    names: [Track Temp, Track Temperature, Road Temp]
