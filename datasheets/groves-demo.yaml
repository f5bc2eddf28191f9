# A tactical-grade IMU with the error magnitudes of Groves' demos
# (INS_GNSS_Demo_3; groves-model.md §5): the reference point that a basic
# filter calibrates comfortably.
name: Tactical-grade reference IMU (Groves demo values)
source: "Groves, Principles of GNSS, Inertial, and Multisensor Integrated Navigation Systems, 2nd ed., MATLAB INS_GNSS_Demo_3 (groves-model.md §5): ~1 mg, ~10 deg/h, 100 ug/rtHz, 0.01 deg/rth, 0.05 % SF and cross-axis, 1 deg/h/g"
sigma: 1
accelerometer:
  bias: 1 mg
  noise: 100 ug/rtHz
  scale_factor: 0.05 %
  cross_axis: 0.05 %
gyroscope:
  bias: 10 deg/h
  noise: 0.01 deg/rth
  scale_factor: 0.05 %
  cross_axis: 0.05 %
  g_sensitivity: 1 deg/h/g
