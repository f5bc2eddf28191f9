# The error magnitudes of Groves' demos (INS_GNSS_Demo_3; groves-model.md
# §5): about 1 mg, 10 deg/h, and 0.05 % scale factor and cross-axis on both
# sensors. Its gyro scale factor and cross-axis (0.05 %) are above the
# study's tactical level (0.03 %, 0.02 %), and that alone puts it at the
# pass/fail edge of a basic filter (score about 2 on both profiles): a
# marginal verdict worth seeing, not a reference point. The study's own
# tactical level is datasheets/tactical.yaml.
name: Groves demo IMU (INS_GNSS_Demo_3 magnitudes)
source: "Groves, Principles of GNSS, Inertial, and Multisensor Integrated Navigation Systems, 2nd ed., MATLAB INS_GNSS_Demo_3 (groves-model.md §5): ~1 mg, ~10 deg/h, 100 ug/rtHz, 0.01 deg/rth, 0.05 % SF and cross-axis, 1 deg/h/g"
sigma: 1
grade: tactical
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
