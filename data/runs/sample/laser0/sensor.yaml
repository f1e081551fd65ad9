sensor_type: line_laser
frame: cam0
plane: [0, -0.9975611956, 0.06979728494, 0.035]
color: red
