# 2D Datarecording (2D Debus & Diebold) ASCII/CSV exports of the Analyzer.
name: 2d
description: 2D Analyzer CSV exports
source: >-
  no public description of the export was found: the names are those a 2D
  motorcycle setup commonly carries (English and German), an assumption; so
  are the signs (tirelab's: lean positive right, lateral acceleration and yaw
  rate positive turning left). The sign check names any channel that
  disagrees; extend this profile with your channel names (extends: 2d).
channels:
  speed:
    names: [Speed, Vehicle Speed, GPS Speed, Geschwindigkeit, v]
  lean:
    names: [Lean Angle, Roll Angle, Roll, Schraeglage, Schräglage, Rollwinkel]
  lateral_acceleration:
    names: [GPS Lat Acc, Lat Acc GPS, Querbeschleunigung GPS]
  longitudinal_acceleration:
    names: [Long Acc, Lon Acc, Longitudinal Acc, Laengsbeschleunigung, Längsbeschleunigung]
  yaw_rate:
    names: [Yaw Rate, Gierrate, Giergeschwindigkeit]
  wheel_speed_front:
    names: [Wheel Speed Front, Front Wheel Speed, Raddrehzahl vorne]
  wheel_speed_rear:
    names: [Wheel Speed Rear, Rear Wheel Speed, Raddrehzahl hinten]
  throttle:
    names: [Throttle, Throttle Position, Gasgriff, Drosselklappe]
  brake_pressure_front:
    names: [Brake Pressure Front, Bremsdruck vorne]
  brake_pressure_rear:
    names: [Brake Pressure Rear, Bremsdruck hinten]
  latitude:
    names: [GPS Latitude, Latitude, Breite]
  longitude:
    names: [GPS Longitude, Longitude, Laenge, Länge]
  T_air:
    names: [Air Temp, Lufttemperatur]
  T_track:
    names: [Track Temp, Streckentemperatur, Asphalttemperatur]
