# The default stack of DESIGN.md for the Panda, written out (docs/configuration.md explains each
# key). Loading a file with no `tasks` and `levels` gives the same stack.
layout: augmented
m: 6
dt: 0.001
fade_time: 0.5
gains:
  K_qp: [600, 600, 600, 600, 250, 150, 50]
  K_qd: [50, 50, 50, 50, 30, 25, 15]
supervisor:
  enabled: true
  threshold: 0.012
  release: 0.004
  dwell_on: 0.25
  dwell_off: 0.4
tasks:
  - {name: joint_limits, type: joint_limits, position: true, velocity: true, acceleration: true, jerk: true, tracking_error_max: 0.2}
  - {name: cartesian_limits, type: cartesian_limits, p_min: [0.1, -0.6, 0.05], p_max: [0.85, 0.6, 1.0]}
  - {name: torque_limits, type: torque_limits, scale: 1.0}
  - {name: clik, type: clik, K_p: [10, 10, 10, 10, 10, 10]}
  - {name: target, type: target, position: [0.7, 0.0, 0.4], K_t: 4.0, max_linear_speed: 0.5}
  - {name: yield, type: yield, gain: 5.0, active: false}
  - {name: posture, type: posture, gain: 2.0}
  - {name: regularisation, type: regularisation, rho: 0.01, part: both, mode: magnitude}
levels:
  - {name: hard, tasks: [joint_limits, cartesian_limits]}
  - {name: torque, tasks: [torque_limits]}
  - {name: clik, tasks: [clik]}
  - {name: target, tasks: [target, yield]}
  - {name: posture, tasks: [posture]}
  - {name: regularisation, tasks: [regularisation]}
