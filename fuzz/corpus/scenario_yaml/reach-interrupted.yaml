# Experiment 2 of the paper (Fig. 3): from the ready pose the robot is sent to (0.7, 0, 0.4) with
# the same orientation; part-way the person grasps the tool, stops it and guides it to about
# (0.42, 0.08, 0.24), holds, and lets go. Schema: docs/scenarios.md.
name: reach-interrupted
kind: reach-interrupted
description: A reach to (0.7, 0, 0.4) stopped by the person and guided to (0.42, 0.08, 0.24).
duration: 10.0
seed: 1

robot:
  model: ../models/panda/panda.xml

plant:
  scene: ../models/scenes/panda_table.xml

controller:
  box: {min: [0.2, -0.5, 0.05], max: [0.8, 0.5, 0.9]}
  # As in lift.yaml: a reach slow enough not to switch by its own tracking error, and half the
  # joint limits as margin.
  target: {max_linear_speed: 0.1}
  joint_limits_scale: 0.5

target:
  position: [0.70, 0.0, 0.40]

# The hand's path in W: it takes the tool where it is at the grasp (the first waypoint is the
# tool's position at 0.8 s in this scenario without the person), holds it there, stopping the
# reach, then guides it down and to the side, holds, and lets go.
human:
  grasp_time: 0.8
  release_time: 7.0
  stiffness: 1500.0
  damping: 80.0
  force_limit: 40.0
  relative: false
  waypoints:
    - {t: 0.8, p: [0.3813, 0.0, 0.4693]}
    - {t: 1.8, p: [0.3813, 0.0, 0.4693]}
    - {t: 4.0, p: [0.42, 0.08, 0.24]}

outputs:
  snapshots:
    - {name: grasped, t: 0.9}
    - {name: guided, t: 4.0}
