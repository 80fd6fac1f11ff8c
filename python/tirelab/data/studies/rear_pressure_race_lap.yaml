# How the rear's cold inflation pressure moves its tread core on a lap at a
# racer's pace from warmers (80 degC for an hour, 2 min on the grid), on
# Moto3-size slicks: the demo's study (`make demo`).
name: rear_pressure_race_lap
description: rear cold pressure 1.6 to 2.0 bar, one lap at a racer's pace from warmers, Moto3-size slicks
base:
  bike: pre_moto3_moto3_tires
  maneuver: {kind: lap, laps: 1, lateral_acceleration: 11 m/s^2, braking: 9 m/s^2}
  rider: {grip_pace: 0.5}
  start: {kind: warmers, temperature: 80 degC, duration: 60 min, wait: 2 min}
  weather: {T_air: 25 degC, T_track: 35 degC}
factors:
  tires.rear.inflation.pressure: [1.6 bar, 1.8 bar, 2.0 bar]
