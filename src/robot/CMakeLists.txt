find_package(mujoco REQUIRED)
find_package(yaml-cpp REQUIRED)

ahqp_add_library(robot
  SOURCES error_text.cpp limits_file.cpp mujoco_handlers.cpp payload.cpp robot_data.cpp robot_model.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS mujoco::mujoco yaml-cpp)
