# How hot the warmers and the rear's cold pressure set the first lap at a
# racer's pace (2 min on the grid after an hour in the warmers), on
# Moto3-size slicks: time in the window, peaks, the pressure's rise. The
# demo's study (`make demo`).
name: warmers_and_pressure_race_lap
description: warmers 80 or 95 degC, rear cold pressure 1.7 or 1.9 bar, one lap at a racer's pace, Moto3-size slicks
base:
  bike: pre_moto3_moto3_tires
  maneuver: {kind: lap, laps: 1, lateral_acceleration: 11 m/s^2, braking: 9 m/s^2}
  rider: {grip_pace: 0.5}
  start: {kind: warmers, temperature: 80 degC, duration: 60 min, wait: 2 min}
  weather: {T_air: 25 degC, T_track: 35 degC}
factors:
  start.temperature: [80 degC, 95 degC]
  tires.rear.inflation.pressure: [1.7 bar, 1.9 bar]
