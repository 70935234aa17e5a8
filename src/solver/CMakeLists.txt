ahqp_add_library(solver
  SOURCES
    hlsp_status.cpp
    hlsp_settings.cpp
    hlsp_problem.cpp
    householder_qr.cpp
    hlsp_solver.cpp
  PUBLIC_DEPS Eigen3::Eigen)
