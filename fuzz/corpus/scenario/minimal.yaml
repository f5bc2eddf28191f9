profile: car
mode: ins
imu: {}
