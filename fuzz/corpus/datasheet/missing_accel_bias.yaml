name: Test IMU
source: "test"
accelerometer:

  noise: 100 ug/rtHz
gyroscope:
  bias: 10 deg/h
  noise: 0.01 deg/rth
