# The seed paper's pairing: Bosch BMA180 accelerometer with ST L3G4200D gyro.
# Ranges: the accelerometer scale factor is printed as 1.5 % to 3 %
# (full-scale dependent): the 3 % end is taken, the worst case a design
# review must allow for. The gyro bias is ±10 to ±75 deg/s with full
# scale: ±10 deg/s is taken, the 250 dps range a car or a
# drone uses.
name: Bosch BMA180 + ST L3G4200D
source: "BMA180 and L3G4200D figures as quoted in Martin, Groves & Newman, NAVIGATION 63(2) 2016, Table 2 (docs/method.md §4); L3G4200D bias/noise cross-checked against the I3G4250D table"
sigma: 1
grade: consumer   # uncalibrated consumer MEMS: sets the typical value of any figure left out
accelerometer:
  bias: 0.588 m/s^2
  noise: 0.00147 m/s^2/rtHz
  scale_factor: 3 %
  cross_axis: 1.75 %
gyroscope:
  bias: 10 deg/s
  noise: 0.03 deg/s/rtHz
  scale_factor: 4 %
  # cross_axis and g_sensitivity: not specified (docs/method.md §4): assumed, and the report says so
