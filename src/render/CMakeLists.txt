find_package(mujoco REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_library(AHQP_LODEPNG_LIBRARY lodepng REQUIRED)
find_library(AHQP_EGL_LIBRARY EGL REQUIRED)
ahqp_add_library(render
  SOURCES snapshot_renderer.cpp egl_context.cpp log_plots.cpp overlay_drawing.cpp
          video_writer.cpp live_window.cpp
  PUBLIC_DEPS Eigen3::Eigen ahqp::analysis
  PRIVATE_DEPS ahqp::robot mujoco::mujoco glfw ${AHQP_LODEPNG_LIBRARY} ${AHQP_EGL_LIBRARY})
