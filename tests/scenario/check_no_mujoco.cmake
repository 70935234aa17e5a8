# Issue 13.4: MuJoCo appears only in the robot, sim and render layers. Every other layer's sources
# and headers (scenario, faults, controller, tasks, solver, io, viewer, franka, analysis, yaml, the
# command line, the Python module, the examples) may neither include a MuJoCo header nor name
# mjModel/mjData or call an mj*_ function; they reach the simulator through sim::MujocoPlant.
#   cmake -DSOURCE_DIR=<repository> -P check_no_mujoco.cmake
cmake_policy(SET CMP0007 NEW)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_no_mujoco: pass -DSOURCE_DIR=<repository>")
endif()
# One line matching any of these is MuJoCo use. (The plant's forward-declared handles mjModel_,
# mjData_ and its accessors plant.mj_model() are not: they do not reach into MuJoCo.)
set(_patterns
    "#[ \t]*include[ \t]*[<\"]mujoco"
    "(^|[^_A-Za-z0-9])mj(Model|Data)([^_A-Za-z0-9]|$)"
    "(^|[^.>_A-Za-z0-9])mj[a-z]*_[A-Za-z0-9]+[ \t]*\\(")

function(_mujoco_lines file out)
  set(found "")
  foreach(pattern ${_patterns})
    file(STRINGS "${file}" lines REGEX "${pattern}")
    list(APPEND found ${lines})
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

# The patterns must find MuJoCo where it is (the plant), or this check could not fail.
_mujoco_lines("${SOURCE_DIR}/src/sim/mujoco_plant.cpp" _plant)
list(LENGTH _plant _plant_hits)
if(_plant_hits LESS 10)
  message(FATAL_ERROR "check_no_mujoco: the patterns find only ${_plant_hits} MuJoCo lines in "
                      "src/sim/mujoco_plant.cpp; they are broken")
endif()

file(GLOB_RECURSE _files LIST_DIRECTORIES false
     "${SOURCE_DIR}/src/*.cpp" "${SOURCE_DIR}/src/*.hpp" "${SOURCE_DIR}/include/*.hpp"
     "${SOURCE_DIR}/apps/*.cpp" "${SOURCE_DIR}/apps/*.hpp" "${SOURCE_DIR}/python/src/*.cpp"
     "${SOURCE_DIR}/examples/*.cpp")
set(_checked 0)
set(_scenario 0)
set(_bad "")
foreach(file ${_files})
  file(RELATIVE_PATH rel "${SOURCE_DIR}" "${file}")
  if(rel MATCHES "^(src|include/ahqp)/(robot|sim|render)/")
    continue()
  endif()
  math(EXPR _checked "${_checked} + 1")
  if(rel MATCHES "^(src|include/ahqp)/scenario/")
    math(EXPR _scenario "${_scenario} + 1")
  endif()
  _mujoco_lines("${file}" hits)
  foreach(line ${hits})
    string(STRIP "${line}" line)
    string(APPEND _bad "\n  ${rel}: ${line}")
  endforeach()
endforeach()
if(_scenario LESS 10)
  message(FATAL_ERROR "check_no_mujoco: only ${_scenario} files of the scenario layer found")
endif()
if(_bad)
  message(FATAL_ERROR "MuJoCo outside robot, sim and render:${_bad}")
endif()
message(STATUS "check_no_mujoco: ${_checked} files (${_scenario} of the scenario layer) use no "
               "MuJoCo")
