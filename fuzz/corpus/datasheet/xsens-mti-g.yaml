# Xsens MTi-G, a factory-calibrated IMU (~$2,500), figures as the seed paper.
# Ranges: accel noise 0.002 to 0.004 m/s^2/rtHz and gyro noise 0.05 to
# 0.1 deg/s/rtHz; the upper ends are the wide-range options (±18 g,
# ±1200 deg/s): the lower ends (default ranges) are
# taken. Alignment "within 0.1 deg" is the housing alignment, used as the
# cross-axis figure (converted by its sine). Gyro scale factor "not
# calibrated": no figure, assumed and reported.
name: Xsens MTi-G
source: "Martin, Groves & Newman, NAVIGATION 63(2) 2016, Table 2 (docs/method.md §4); noise options and alignment from Xsens MT0100P.N pp.9, 17"
sigma: 1
grade: industrial   # factory-calibrated module (MT0100P.N: gain matrix, bias and temperature models per unit), not consumer MEMS despite its 1 deg/s bias
accelerometer:
  bias: 0.02 m/s^2
  noise: 0.002 m/s^2/rtHz
  scale_factor: 0.03 %
  cross_axis: 0.1 deg
gyroscope:
  bias: 1 deg/s
  noise: 0.05 deg/s/rtHz
  cross_axis: 0.1 deg
