# Secondary sources; the related LSM6DSO32 primary table
# gives ±0.5 % sensitivity tolerance for both sensors, taken here as the
# scale-factor figure of the same family.
name: STMicroelectronics LSM6DSOX
source: "DS12814 values via secondary sources: gyro ±1 dps zero-rate, 3.8 mdps/rtHz; accel ±20 mg zero-g, 70 ug/rtHz; sensitivity tolerance ±0.5 % from LSM6DSO32 DocID032891 Rev 1 Table 3 p.26"
sigma: 1          # ST typical values are spreads, not bounds: taken as 1 sigma
grade: consumer   # uncalibrated consumer MEMS: sets the typical value of any figure left out
accelerometer:
  bias: 20 mg
  noise: 70 ug/rtHz
  scale_factor: 0.5 %
gyroscope:
  bias: 1 deg/s
  noise: 3.8 mdps/rtHz
  scale_factor: 0.5 %
