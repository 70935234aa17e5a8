# Hand guiding (issue 12.1): the Panda holds its ready pose; a person grasps the tool and guides it
# along an L-shaped path (0.30 m sideways, then 0.18 m forward and down) at 0.2 m/s, holds and
# lets go. The person eases off (human.model: easing): they advance along their path only as fast
# as the tool keeps up and stop pushing once they are there, so the effort figures
# (guidance_force_mean_N, guidance_force_peak_N, guidance_apparent_damping_Nspm; docs/scenarios.md)
# are what such a person needs. The hand's force is not capped (force_limit 200 N).
# Schema: docs/scenarios.md.
name: guidance
kind: generic
description: A person guides the tool along an L-shaped path at 0.2 m/s (its own pace) and lets go.
duration: 9.0
seed: 1

robot:
  model: ../../models/panda/panda.xml

plant:
  scene: ../../models/scenes/panda_table.xml
  noise: {q_stddev: 0.0, dq_stddev: 0.0}

controller:
  box: {min: [0.2, -0.5, 0.05], max: [0.8, 0.5, 0.9]}
  joint_limits_scale: 0.5
  yield: {cartesian: true}  # the free behaviour's Cartesian admittance (docs/controller.md)

human:
  model: easing
  max_push: 25.0  # N: the person waits rather than push harder (25 N = 500 N/m x 0.05 m)
  relax_time: 0.5
  grasp_time: 0.5
  release_time: 7.5
  stiffness: 500.0
  damping: 30.0
  force_limit: 200.0
  relative: true
  interpolation: linear
  waypoints:
    - {t: 0.5, p: [0.0, 0.0, 0.0]}
    - {t: 1.0, p: [0.0, 0.0, 0.0]}
    - {t: 2.5, p: [0.0, 0.30, 0.0]}
    - {t: 3.4, p: [0.10, 0.30, -0.15]}

outputs:
  plots: true
  snapshots:
    - {name: grasped, t: 0.6}
    - {name: guided, t: 5.0}
