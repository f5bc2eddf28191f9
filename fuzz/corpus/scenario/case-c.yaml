# Oracle case c (tests/oracle/README.md): tactical IMU with fixed errors,
# loosely coupled on Groves' Profile_1, every GNSS error off. Run from the
# project root with his profiles beside it (or change the path below to
# your copy of Profile_1.csv from his code release):
#   imucheck trace tests/data/trace-c.yaml --out /tmp/trace-c
profile: car
mode: lc
seed: 1
imu:
  b_a: [0.0088259849999999997, -0.012748645000000001, 0.0078453200000000011]
  b_g: [-4.3633231300000001e-05, 6.3025778544444449e-05, -3.878509448888889e-05]
  M_a: [[5.0e-4, -3.0e-4, 2.0e-4], [-1.5e-4, -6.0e-4, 2.5e-4], [-2.5e-4, 1.0e-4, 4.5e-4]]
  M_g: [[4.0e-4, -3.0e-4, 2.5e-4], [0, -3.0e-4, -1.5e-4], [0, 0, -3.5e-4]]
  G_g: [[4.4493513381226006e-07, -5.4380960799276243e-07, -2.9662342254150672e-07],
        [-2.471861854512556e-07, 9.3930750471477136e-07, -7.9099579344401807e-07],
        [1.4831171127075336e-07, 5.4380960799276243e-07, -6.4268408217326458e-07]]
  accel_noise_root_psd: 0
  gyro_noise_root_psd: 0
  accel_quant_level: 0
  gyro_quant_level: 0
init:
  delta_r_eb_n: [0, 0, 0]
  delta_v_eb_n: [0, 0, 0]
  delta_eul_nb_n: [-0.00087266462600000009, 0.00069813170080000001, 0.01745329252]
gnss:
  epoch_interval: 0.5
  init_est_r_ea_e: [0, 0, 0]
  no_sat: 30
  r_os: 2.656175e7
  inclination_deg: 55
  const_delta_lambda_deg: 0
  const_delta_t: 0
  mask_angle_deg: 10
  sis_err_sd: 0
  zenith_iono_err_sd: 0
  zenith_trop_err_sd: 0
  code_track_err_sd: 0
  rate_track_err_sd: 0
  rx_clock_offset: 10000
  rx_clock_drift: 100
  range_rate_los: unrotated
kf:
  init_att_unc: 0.017453292519943295
  init_vel_unc: 0.1
  init_pos_unc: 10
  init_b_a_unc: 0.0098066500000000001
  init_b_g_unc: 4.8481368111111111e-05
  gyro_noise_psd: 3.3846379976520888e-11
  accel_noise_psd: 3.8468153689000013e-06
  accel_bias_psd: 1.0e-7
  gyro_bias_psd: 2.0e-12
  pos_meas_sd: 2.5
  vel_meas_sd: 0.1
