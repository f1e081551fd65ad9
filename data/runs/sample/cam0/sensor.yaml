sensor_type: camera
rate_hz: 5
resolution: [208, 160]
camera_model: pinhole
intrinsics: [198.807, 200.333, 102.689, 85.0399]
distortion_model: radtan
distortion_coefficients: [-0.147005, 0.38485, -0.00347777, 0.00012873]
