name: InvenSense MPU-6050
source: "PS-MPU-6000A-00 Rev 3.4 (08/19/2013) §6.1 p.12 and §6.2 p.13, 25 °C typical"
sigma: 1          # InvenSense typical ± values taken as 1 sigma
grade: consumer   # uncalibrated consumer MEMS: sets the typical value of any figure left out
accelerometer:
  bias: [50 mg, 50 mg, 80 mg]       # zero-G initial calibration tolerance X/Y, Z
  noise: 400 ug/rtHz                # @10 Hz, AFS_SEL=0
  scale_factor: 3 %                 # sensitivity initial calibration tolerance
  cross_axis: 2 %
gyroscope:
  bias: 20 deg/s                    # initial ZRO tolerance
  noise: 0.005 deg/s/rtHz           # @10 Hz, FS_SEL=0
  scale_factor: 3 %                 # −3/+3 % min/max at 25 °C
  cross_axis: 2 %
  g_sensitivity: 0.1 deg/s/g        # linear-acceleration sensitivity
