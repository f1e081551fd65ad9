format: stripe-run/1
name: loop
robot: ers7-simulated
body:
  height: 0.18
  pitch: 0
  roll: 0
chain:
  - joint: head_tilt
    origin: {xyz: [0.067, 0, 0.11], rpy: [0, 0, 0]}
    axis: [0, 1, 0]
  - joint: head_pan
    origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
    axis: [0, 0, 1]
  - joint: head_nod
    origin: {xyz: [0, 0, 0.08], rpy: [0, 0, 0]}
    axis: [0, 1, 0]
  - fixed: cam0
    origin: {xyz: [0.081, 0, -0.015], rpy: [-1.5707963, 0, -1.5707963]}
