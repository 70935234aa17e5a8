# A target outside the Cartesian box of the hard level: the generated x_d must stop on the box
# (15), with the braking distance, and the tool with it. Schema: docs/scenarios.md.
name: reach-box
kind: reach-box
description: Reach for a target beyond the box's far face; x_d stops on the box.
duration: 4.0
seed: 1

robot:
  model: ../models/panda/panda.xml

plant:
  scene: ../models/scenes/panda_table.xml

controller:
  box: {min: [0.2, -0.3, 0.15], max: [0.55, 0.3, 0.8]}
  # Half the joint limits as margin (as in lift.yaml) and a moderate reach speed: at the default
  # 0.5 m/s, x_d braking on the box's corner leaves the tool behind long enough to switch (1.3 s).
  target: {max_linear_speed: 0.25}
  joint_limits_scale: 0.5

# 0.2 m beyond the box's x face and below its floor.
target:
  position: [0.75, 0.1, 0.10]

outputs:
  snapshots:
    - {name: half_way, t: 1.0}
