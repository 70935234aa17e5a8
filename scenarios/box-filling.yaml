# Experiment 3 of the paper (Fig. 4): collaborative box filling. An open container on the table
# (inner 0.30 x 0.12 m, walls 0.08 m high, far wall's inner face at x = 0.70 m); items of
# 0.06 x 0.08 x 0.05 m, 0.2 kg, friction 0.5 (models/scenes/panda_box_filling.xml). The person
# has dropped item 1 loosely inside at a seeded place at least 30 mm from the far wall. The robot
# holds item 2, lowers it behind item 1 and pushes along the long axis (x) towards a target beyond
# the wall: item 1 slides until both rest against the wall, the contact makes e_q grow, the free
# behaviour sets the new equilibrium, the robot releases and retracts. Then it takes item 3 from
# its pick pose beside the container and does the same. No contact trajectory is planned: every
# target below is a waypoint of free space or a point beyond the wall (the push targets put the
# held item's far side 50 mm past where the items, packed against the wall, would leave it).
# Schema: docs/scenarios.md.
name: box-filling
kind: box-filling
description: Push items together against the container's far wall (Experiment 3).
duration: 30.0
seed: 1

robot:
  model: ../models/panda/panda.xml

plant:
  scene: ../models/scenes/panda_box_filling.xml

controller:
  box: {min: [0.2, -0.5, 0.04], max: [0.8, 0.5, 0.9]}
  target: {max_linear_speed: 0.15, K_t: 2.0}
  joint_limits_scale: 0.5

box_filling:
  far_wall_geom: far_wall
  items: [item1, item2, item3]
  # Item 1's centre x: its far face 30 to 160 mm from the wall, its near face beyond the place
  # where item 2 is lowered (centre x 0.44, faces 0.41..0.47).
  item1_x_range: [0.51, 0.64]
  item_half_length: 0.03

# The tool centre point is 27 mm above a held item's centre (the keyframe's item 2).
grasps:
  - {t: 0.0, object: item2, action: attach}
  - {t: 10.5, object: item2, action: release}
  - {t: 16.0, object: item3, action: attach}
  - {t: 26.0, object: item3, action: release}

target:
  position: [0.44, 0.0, 0.16]
target_events:
  - {t: 4.0, position: [0.44, 0.0, 0.062]}     # lower item 2 into the container
  - {t: 6.0, position: [0.660, 0.0, 0.062]}    # push towards a point beyond the wall
  - {t: 11.0, position: [0.61, 0.0, 0.16]}     # retract
  - {t: 12.0, position: [0.55, 0.22, 0.16]}    # above item 3's pick pose
  - {t: 14.0, position: [0.55, 0.22, 0.052]}   # down to item 3
  - {t: 16.5, position: [0.55, 0.22, 0.16]}    # lift it
  - {t: 18.0, position: [0.44, 0.0, 0.16]}     # over the container
  - {t: 20.0, position: [0.44, 0.0, 0.062]}    # lower item 3
  - {t: 22.0, position: [0.600, 0.0, 0.062]}   # push towards a point beyond the wall
  - {t: 26.5, position: [0.55, 0.0, 0.16]}     # retract

outputs:
  snapshots:
    - {name: start, t: 0.0}
    - {name: item2_lowered, t: 5.9}
    - {name: item2_pushed, t: 10.4}
    - {name: item3_pushed, t: 25.9}
