find_package(mujoco REQUIRED)
find_package(yaml-cpp REQUIRED)
# URDF files are validated with urdfdom before MuJoCo loads them (src/robot/urdf_check.cpp).
find_package(urdfdom REQUIRED)

ahqp_add_library(robot
  SOURCES error_text.cpp limits_file.cpp mujoco_error_handlers.cpp payload.cpp robot_data.cpp robot_description.cpp
    robot_model.cpp urdf_check.cpp urdf_limits.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS mujoco::mujoco yaml-cpp urdfdom::urdfdom_model)
