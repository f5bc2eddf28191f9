name: Test IMU
source: "test"
accelerometer:
  bias: 1 mg
  noise: 100 ug/rtHz
gyroscope:
  bias: 10 deg/h
  noise: 0.01 deg/rth
sigma: 0
