find_package(mujoco REQUIRED)

ahqp_add_library(sim
  SOURCES
    plant_status.cpp
    plant_settings.cpp
    force_impulse.cpp
    human_hand.cpp
    spring_wall.cpp
    model_perturbation.cpp
    mujoco_plant.cpp
  PUBLIC_DEPS ahqp::robot Eigen3::Eigen
  PRIVATE_DEPS mujoco::mujoco)
