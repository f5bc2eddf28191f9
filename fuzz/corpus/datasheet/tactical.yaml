# The study's tactical level (Martin, Groves & Newman 2016; docs/method.md §3,
# table "tactical"): the least accelerometer bias (1 mg) and gyro bias
# (10 deg/h) of its search space, its least noises (100 ug/rtHz,
# 0.01 deg/rth) and its tactical higher-order errors. The reference point
# the published boundary is drawn around; a basic filter calibrates it
# comfortably. (Groves' demo magnitudes, with larger gyro scale factor and
# cross-axis, are datasheets/groves-demo.yaml.)
name: Tactical-grade reference IMU (study's tactical level)
source: "Martin, Groves & Newman, In-run calibration limits of inertial sensors, NAVIGATION 63(2), 2016: search space and higher-order level 'tactical' (docs/method.md §3)"
sigma: 1
grade: tactical
accelerometer:
  bias: 1 mg
  noise: 100 ug/rtHz
  scale_factor: 0.06 %
  cross_axis: 0.025 %
gyroscope:
  bias: 10 deg/h
  noise: 0.01 deg/rth
  scale_factor: 0.03 %
  cross_axis: 0.02 %
  g_sensitivity: 1 deg/h/g
