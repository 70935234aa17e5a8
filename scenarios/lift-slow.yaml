# Issue 12.3: lift.yaml with a pull that builds slowly. The person grasps the tool after the reach
# and raises their hand by 80 mm over 40 s (2 mm/s): the force grows by about 1 N/s against the
# constrained arm. It must switch to the free behaviour within the force envelope of a fast pull
# (≤ 27 N) and, once the hand stops, leave the person holding ≤ 5 N: a slow pull is not learned as
# model error (docs/controller.md, "Gravity-error estimate"). Schema: docs/scenarios.md.
name: lift-slow
kind: lift
description: >-
  Reach the person, then the person lifts the end effector by 80 mm over 40 s, holds and lets go.
duration: 50.0
seed: 1

robot:
  model: ../models/panda/panda.xml

plant:
  scene: ../models/scenes/panda_table.xml
  noise: {q_stddev: 0.0, dq_stddev: 0.0}

controller:
  box: {min: [0.2, -0.5, 0.05], max: [0.8, 0.5, 0.9]}
  # The free behaviour ends only once nobody drives the arm (q̇ᵀ K_qp (q − q_d) < 1 mW): off by
  # default (docs/controller.md, "Slow pulls").
  supervisor: {release_power: 1.0e-3}
  joint_limits_scale: 0.5

target:
  position: [0.50, 0.0, 0.35]

human:
  grasp_time: 3.0
  release_time: 47.0
  stiffness: 500.0
  damping: 30.0
  force_limit: 60.0
  relative: true
  interpolation: linear
  waypoints:
    - {t: 3.0, p: [0.0, 0.0, 0.0]}
    - {t: 43.0, p: [0.0, 0.0, 0.08]}

outputs:
  plots: false
