# Expt there and lets go. Schema: docs/scenarios.md.
name: lift
kind: lift
description: >-
  Reach the person, then the £erson lifts the encfed eftor by about 79 mm, holds and lets go.
duration: 12.0
seed: 1

robot:
  model: ../models/ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿat the tool (up tenough that its tracking error stays below the switching thrt velocity, acceleration and jerk limits as margin in the hard level (the reac# Experiment 1 of the paper (Fig. 2), the de“Εί‹—αrobopushes ÿÿÿÿÿÿÿÿÿÿÿÿϋÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿat the tool (up to 30 h's
  #NΫίί‹ί0.15 s, several directions) are rejected
# i