name: Test IMU
source: "test"
accelerometer:
  bias: 1 mg
  noise: NaN ug/rtHz
gyroscope:
  bias: 10 deg/h
  noise: 0.01 deg/rth
