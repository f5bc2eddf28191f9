# Accelerometer from the primary table; gyro rows are secondary (a simulation
# script's parameter list whose accelerometer numbers match Table 2).
# Zero-g: the component-level ±25 mg is taken (the board-level ±50 mg
# includes soldering stress that a mounted unit shows: choose that one for a
# finished product).
name: TDK InvenSense ICM-20948
source: "DS-000189 Rev 1.3 (06/02/2017) Table 2 p.12 (accelerometer); gyro ZRO ±5 dps and 0.015 dps/rtHz from a secondary source quoting the datasheet"
sigma: 1
grade: consumer   # uncalibrated consumer MEMS: sets the typical value of any figure left out
accelerometer:
  bias: 25 mg
  noise: 230 ug/rtHz
  scale_factor: 0.5 %
  cross_axis: 2 %
gyroscope:
  bias: 5 deg/s
  noise: 0.015 deg/s/rtHz
  # scale_factor, cross_axis, g_sensitivity: gyro table not retrieved: assumed, and the report says so
