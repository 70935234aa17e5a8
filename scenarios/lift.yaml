# Experiment 1 of the paper (Fig. 2), the demo: the robot reaches the shared workspace on its own
# (only the workspace constraints and the minimum-distance objective (12) towards the person's
# position, no planned trajectory); then the person grasps the tool, pulls it up along +z by
# about 80 mm, holds it there and lets go. Schema: docs/scenarios.md.
name: lift
kind: lift
description: >-
  Reach the person, then the person lifts the end effector by about 80 mm, holds and lets go.
duration: 12.0
seed: 1

robot:
  model: ../models/panda/panda.xml

plant:
  scene: ../models/scenes/panda_table.xml
  noise: {q_stddev: 0.0, dq_stddev: 0.0}

controller:
  box: {min: [0.2, -0.5, 0.05], max: [0.8, 0.5, 0.9]}
  # Half the joint velocity, acceleration and jerk limits as margin in the hard level: with the
  # full limits the reach's start drives joint 1 to its acceleration limit and back, and the
  # torque rate exceeds its limit for 4-9 ticks (the output rate limiter engages).
  joint_limits_scale: 0.5

# The person's position (the minimum-distance objective (12)), in front of the robot.
target:
  position: [0.50, 0.0, 0.35]

human:
  grasp_time: 3.0
  release_time: 9.0
  stiffness: 500.0
  damping: 30.0
  force_limit: 60.0
  relative: true
  waypoints:
    - {t: 3.0, p: [0.0, 0.0, 0.0]}
    - {t: 4.5, p: [0.0, 0.0, 0.08]}

outputs:
  plots: true
  snapshots:
    - {name: start, t: 0.0}
    - {name: reached, t: 2.9}
    - {name: lifted, t: 6.0}
