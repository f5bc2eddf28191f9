name: TDK InvenSense ICM-42688-P
source: "DS-000347 v1.7 p.1 features (noise); ZRO 0.5 dps and zero-g 20 mg from secondary sources quoting the datasheet"
sigma: 1
grade: consumer   # uncalibrated consumer MEMS: sets the typical value of any figure left out
accelerometer:
  bias: 20 mg
  noise: 70 ug/rtHz
gyroscope:
  bias: 0.5 deg/s
  noise: 2.8 mdps/rtHz
