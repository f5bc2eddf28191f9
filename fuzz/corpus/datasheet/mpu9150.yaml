# InvenSense MPU-9150, figures as the seed paper (Martin, Groves & Newman
# 2016, Table 2; docs/method.md §4) took them from the datasheet; checked
# against the MPU-6050 family table (gyro rows agree).
name: InvenSense MPU-9150
source: "PS-MPU-9150A-00 Rev 4.3 §6.1-6.2 as quoted in Martin, Groves & Newman, NAVIGATION 63(2) 2016, Table 2 (docs/method.md §4); g-sensitivity from the MPU-6050 family table, PS-MPU-6000A-00 Rev 3.4 §6.1"
sigma: 1          # InvenSense prints typical values with ±; taken as 1 sigma
grade: consumer   # uncalibrated consumer MEMS: sets the typical value of any figure left out
accelerometer:
  bias: [0.784 m/s^2, 0.784 m/s^2, 1.47 m/s^2]
  noise: 0.0039 m/s^2/rtHz
  scale_factor: 3 %
  # cross_axis: not specified by the datasheet (docs/method.md §4): assumed, and the report says so
gyroscope:
  bias: 20 deg/s
  noise: 0.005 deg/s/rtHz
  scale_factor: 3 %
  cross_axis: 2 %
  g_sensitivity: 0.1 deg/s/g
