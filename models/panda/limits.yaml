# Limits of the Franka Emika Panda (FER) beside panda.xml; positions come from the MJCF joint ranges.
# Sources (see ../shared/reference/panda-parameters.md and README.md):
#   joints: Franka docs control_parameters.html "Limits for Panda" (table 2), the same values as
#           franka_ros franka_description/robots/panda/joint_limits.yaml and libfranka rate_limiting.h;
#   tool:   Franka docs "Limits for Panda", Cartesian limits (table 3).
# Units: rad/s, rad/s^2, rad/s^3, N*m, N*m/s, m/s, rad/s. These are the robot's limits before any
# safety margin (libfranka's rate limiter subtracts margins; the controller applies its own).

# The controlled joints, in this order (MJCF joint names).
joints: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]

dq_max: [2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100]
ddq_max: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
dddq_max: [7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0]
tau_max: [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
dtau_max: [1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0]

tool:
  linear_velocity_max: 1.7
  angular_velocity_max: 2.5
