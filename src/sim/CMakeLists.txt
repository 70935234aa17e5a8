find_package(mujoco REQUIRED)

# The robot layer's target carries the robot headers' dependencies; the plant uses only its
# MuJoCo-free headers (payload, robot interface), so it also builds before that target exists.
set(_sim_public_deps Eigen3::Eigen)
if(TARGET ahqp::robot)
  list(APPEND _sim_public_deps ahqp::robot)
endif()

ahqp_add_library(sim
  SOURCES
    plant_status.cpp
    plant_settings.cpp
    gaz_friction.cpp
    force_impulse.cpp
    human_hand.cpp
    scene_composer.cpp
    mujoco_error_handlers.cpp
    model_perturbation.cpp
    mujoco_plant.cpp
  PUBLIC_DEPS ${_sim_public_deps}
  PRIVATE_DEPS mujoco::mujoco)
