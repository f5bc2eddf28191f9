# Honeywell HG1700 (higher-end version), tactical grade. Noise is printed as
# a maximum random walk (VRW 0.065 fps/rt-hr = 0.0198 m/s/rth; ARW 0.125
# deg/rth), taken as is.
name: Honeywell HG1700
source: "Honeywell brochure N61-1619-000-001 via IS4S NavToolkit hg1700_model(): all 1 sigma; scale factor not in the sheet"
sigma: 1
grade: tactical
accelerometer:
  bias: 1 mg
  noise: 0.0198 m/s/rth
gyroscope:
  bias: 1 deg/h
  noise: 0.125 deg/rth
