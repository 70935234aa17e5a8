# Experiment 2 of the paper (Fig. 3): from the ready pose the robot is sent to (0.7, 0, 0.4) with
# the same orientation; part-way the person grasps the tool, stops it and guides it to about
# (0.42, 0.08, 0.24), holds, and lets go. Schema: docs/scenarios.md.
name: reach-interrupted
kind: reach-interrupted
description: A reach to (0.7, 0, 0.4) stopped by the person and guided to (0.42, 0.08, 0.24).
duration: 11.5
seed: 1

robot:
  model: ../models/panda/panda.xml

plant:
  scene: ../models/scenes/panda_table.xml

controller:
  box: {min: [0.2, -0.5, 0.05], max: [0.8, 0.5, 0.9]}
  # A slow reach, so that the person meets the tool part-way (the hand's first waypoint is where
  # the tool is at 0.6 s at this speed), and half the joint limits as margin (lift.yaml).
  # lead_time: the continuous lead bound (a person holds the tool during the reach; issue 12.6)
  target: {max_linear_speed: 0.1, lead_time: 0.02}
  joint_limits_scale: 0.5

target:
  position: [0.70, 0.0, 0.40]

# The hand's path in W: it takes the tool where it is at the grasp (the first waypoint is the
# tool's position at 0.6 s in this scenario without the person), holds it there, stopping the
# reach, then guides it down and to the side, holds, and lets go.
human:
  grasp_time: 0.6
  release_time: 8.5
  stiffness: 1500.0
  damping: 80.0
  force_limit: 60.0
  relative: false
  waypoints:
    - {t: 0.6, p: [0.3618, 0.0, 0.4735]}
    - {t: 1.6, p: [0.3618, 0.0, 0.4735]}
    - {t: 4.0, p: [0.42, 0.08, 0.24]}

outputs:
  snapshots:
    - {name: grasped, t: 0.7}
    - {name: guided, t: 4.0}
