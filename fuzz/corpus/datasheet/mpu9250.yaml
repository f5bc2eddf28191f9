name: InvenSense MPU-9250
source: "PS-MPU-9250A-01 Rev 1.0 (01/17/2014) Table 1 p.8 and Table 2 p.9, 25 °C typical"
sigma: 1          # InvenSense typical ± values taken as 1 sigma
grade: consumer   # uncalibrated consumer MEMS: sets the typical value of any figure left out
accelerometer:
  bias: [60 mg, 60 mg, 80 mg]       # zero-G initial tolerance X,Y and Z, component level
  noise: 300 ug/rtHz                # low-noise mode
  scale_factor: 3 %
  cross_axis: 2 %
gyroscope:
  bias: 5 deg/s                     # initial ZRO tolerance (not the 20 deg/s of the MPU-6000 document)
  noise: 0.01 deg/s/rtHz
  scale_factor: 3 %
  cross_axis: 2 %
  # g_sensitivity: not listed in Table 1: assumed, and the report says so
