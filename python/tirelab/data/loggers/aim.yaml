# AiM loggers (MyChron, Solo 2 DL, EVO, MXm, MXS ...): Race Studio 2 and 3 CSV
# exports, and .xrk / .xrz files. Names as Race Studio 3 exports them; the
# first name found is taken, ignoring case, spaces and underscores.
name: aim
description: AiM Race Studio CSV exports and .xrk/.xrz files
source: >-
  channel names and units of a Race Studio 3 CSV export (the test data of the
  libxrk project, a car session); signs measured on that file over a right
  turn (t = 550-553 s, heading rising 165 -> 216 deg): GPS LatAcc, LateralAcc,
  YawRate and GPS Gyro positive turning right, GPS LonAcc negative braking.
  The lean channel's name and sign are an assumption (no bike file seen):
  positive leaning right. The sign check names any channel that disagrees.
channels:
  speed:
    names: [GPS Speed, Speed, Vehicle Speed, Speed GPS]
  lean:
    names: [Lean Angle, LeanAngle, Roll Angle, GPS Roll, Roll]
  lateral_acceleration:
    # ground-plane accelerations only: a leaning bike's body-fixed LateralAcc reads about 0 in a turn
    names: [GPS LatAcc, GPS LateralAcc]
    sign: -1
  longitudinal_acceleration:
    names: [GPS LonAcc, GPS InlineAcc]
  yaw_rate:
    names: [GPS Gyro, GPS Yaw Rate, YawRate]
    sign: -1
  wheel_speed_front:
    names: [Speed Front, Front Wheel Speed, WheelSpdF, Front Speed]
  wheel_speed_rear:
    names: [Speed Rear, Rear Wheel Speed, WheelSpdR, Rear Speed]
  throttle:
    names: [Throttle-pct, TPS, Throttle, Throttle Pos]
  brake_pressure_front:
    names: [Brake Press Front, BrakePressFront, BRK, Brake Pressure]
  brake_pressure_rear:
    names: [Brake Press Rear, BrakePressRear]
  latitude:
    names: [GPS Latitude]
  longitude:
    names: [GPS Longitude]
  T_air:
    names: [Air Temp, AirTemp, Ambient Temp]
  T_track:
    names: [Track Temp, TrackTemp, Road Temp, Asphalt Temp]
