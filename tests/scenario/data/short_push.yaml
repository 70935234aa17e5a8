# A short run for the tests: hold the ready pose (noisy measurement, perturbed link masses), one
# push at the tool.
name: short-push
kind: disturbance
duration: 1.5
seed: 7
robot:
  model: ../../../models/panda/panda.xml
plant:
  scene: ../../../models/scenes/panda_table.xml
  noise: {q_stddev: 1.0e-5, dq_stddev: 1.0e-4}
  link_mass_random_fraction: 0.05
controller:
  box: {min: [0.2, -0.5, 0.05], max: [0.8, 0.5, 0.9]}
disturbances:
  - {t: 0.5, duration: 0.1, direction: [1, 0, 0], magnitude: 20.0, profile: half_sine}
outputs:
  plots: false
