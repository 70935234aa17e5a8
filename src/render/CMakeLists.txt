find_package(mujoco REQUIRED)
find_library(AHQP_LODEPNG_LIBRARY lodepng REQUIRED)
find_library(AHQP_EGL_LIBRARY EGL REQUIRED)
ahqp_add_library(render
  SOURCES snapshot_renderer.cpp egl_context.cpp log_plots.cpp
  PUBLIC_DEPS Eigen3::Eigen ahqp::analysis
  PRIVATE_DEPS mujoco::mujoco ${AHQP_LODEPNG_LIBRARY} ${AHQP_EGL_LIBRARY})
