format: stripe-calibration/1
camera:
  intrinsics: [198.807, 200.333, 102.689, 85.0399]
  distortion_coefficients: [-0.147005, 0.38485, -0.00347777, 0.00012873]
  resolution: [208, 160]
laser_plane:
  frame: cam0
  plane: [0.0486881396018, -0.991809119168, 0.118085292045, 0.0371086069644]
camera_mount:
  xyz: [-0.00110866373109, 0.00108999624265, -0.00125234516816]
  rpy: [-0.00112163941787, -0.0019130590867, -0.00553352810898]
ground_bias:
  body_height: -0.00188345851804
  body_pitch: -0.0113371455143
  body_roll: 0.00482141832642
simulation:
  scene: loop
  seed: 7
  frames: 667
  speed_scale: 1.263959665
  yaw_drift_per_meter: -0.1215625119
  lateral_drift_per_meter: -0.05050974046
  turn_gain: 1.032946285
  joint_latency_seconds: 0.006
  joint_noise_radians: 0.003490658504
