# Experiment 2 of the paper (Fig. 3) on the KUKA LBR iiwa 14: from the home pose the robot is sent
# to (0.85, 0, 0.4) with the same orientation; part-way the person grasps the flange, stops it
# and guides it to about (0.55, 0.12, 0.22), holds, and lets go. The Panda's
# scenarios/reach-interrupted.yaml with positions for this arm. Schema: docs/scenarios.md.
name: iiwa14-reach-interrupted
kind: reach-interrupted
description: iiwa 14, a reach to (0.85, 0, 0.4) stopped by the person and guided to (0.55, 0.12, 0.22).
duration: 11.5
seed: 1

robot:
  model: ../../models/iiwa14

plant:
  scene: ../../models/scenes/iiwa14_table.xml

controller:
  box: {min: [0.2, -0.5, 0.05], max: [0.9, 0.5, 0.9]}
  # lead_time: the continuous lead bound (a person holds the tool during the reach; issue 12.6)
  target: {max_linear_speed: 0.1, lead_time: 0.02}
  joint_limits_scale: 0.5

tool_point: flange

target:
  position: [0.85, 0.0, 0.40]

# The hand's path in W: it takes the flange where it is at the grasp (the first waypoint is the
# flange's position at 0.6 s in this scenario without the person), holds it there, stopping the
# reach, then guides it down and to the side, holds, and lets go.
human:
  grasp_time: 0.6
  release_time: 8.5
  stiffness: 1500.0
  damping: 80.0
  force_limit: 60.0
  relative: false
  waypoints:
    - {t: 0.6, p: [0.5744, 0.0, 0.4773]}
    - {t: 1.6, p: [0.5744, 0.0, 0.4773]}
    - {t: 4.0, p: [0.55, 0.12, 0.22]}

outputs:
  snapshots:
    - {name: grasped, t: 0.7}
    - {name: guided, t: 4.0}
