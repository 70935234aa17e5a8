# The franka layer's end-to-end tests: libfranka's own example programs and `ahqp run --robot`
# against `ahqp franka-sim` on 127.0.0.1 (docs/franka.md). FCI's command port is fixed (1337), so
# every test that starts a simulator holds the RESOURCE_LOCK fci_port.
if(NOT TARGET ahqp_franka OR NOT TARGET ahqp_cli)
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)
# The torque callback and the control loop without a robot (its own executable: it counts
# allocations with a global operator new).
add_executable(test_franka_callback test_torque_callback.cpp)
target_include_directories(test_franka_callback PRIVATE "${AHQP_SOURCE_DIR}/src/franka")
target_link_libraries(test_franka_callback PRIVATE ahqp::franka ahqp::scenario Franka::Franka
                      GTest::gtest_main)
target_compile_definitions(test_franka_callback PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_franka_callback PROPERTIES LABELS franka)

add_library(ahqp_franka_realtime_shim SHARED realtime_shim.cpp)
# A libfranka client that provokes one reflex on purpose and recovers (the reflex CTests below).
add_executable(ahqp_franka_reflex_client reflex_client.cpp)
target_link_libraries(ahqp_franka_reflex_client PRIVATE Franka::Franka)
set(_driver "${CMAKE_CURRENT_SOURCE_DIR}/run_against_sim.py")
set(_quiet "${CMAKE_CURRENT_SOURCE_DIR}/quiet.yaml")
set(_out "${CMAKE_CURRENT_BINARY_DIR}/out")

# ahqp_franka_sim_test(NAME SCENARIO FILE [DRIVER_ARGS ...] CLIENT ...)
function(ahqp_franka_sim_test name)
  cmake_parse_arguments(ARG "" "SCENARIO;TIMEOUT" "DRIVER_ARGS;CLIENT" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${name}
    COMMAND /usr/bin/python3 ${_driver} --ahqp $<TARGET_FILE:ahqp_cli> --scenario ${ARG_SCENARIO}
            --out ${_out}/${name} --timeout ${ARG_TIMEOUT} ${ARG_DRIVER_ARGS} -- ${ARG_CLIENT})
  set_tests_properties(${name} PROPERTIES RESOURCE_LOCK fci_port TIMEOUT 300 LABELS franka)
endfunction()

if(AHQP_LIBFRANKA_EXAMPLES_DIR)
  set(_examples "${AHQP_LIBFRANKA_EXAMPLES_DIR}")
  set(_shim --preload $<TARGET_FILE:ahqp_franka_realtime_shim>)
  # echo_robot_state reads 100 states and prints them: the handshake and the state stream.
  ahqp_franka_sim_test(franka_example_echo_robot_state SCENARIO ${_quiet}
    DRIVER_ARGS ${_shim} --expect "\"tau_J\": " --expect "Done\\."
                --metric "reflexes=eq:0" --metric "ticks=ge:100"
    CLIENT ${_examples}/echo_robot_state {host})
  # communication_test: a joint position motion to its start, then 10 s of zero-torque control
  # counting the commands the robot received.
  ahqp_franka_sim_test(franka_example_communication_test SCENARIO ${_quiet}
    DRIVER_ARGS ${_shim} --sim-arg=--lockstep
                --expect "Finished moving to initial joint configuration"
                --expect "Finished test, shutting down example" --expect "Avg: 1\\.00"
                --reject "WARNING: THIS SETUP" --metric "reflexes=eq:0" --metric "motions=eq:2"
                --metric "commands=ge:10000" --metric "max_missed_in_row=eq:0"
    CLIENT ${_examples}/communication_test {host})
  # generate_joint_position_motion: the move to the start, then a 5 s joint position motion.
  ahqp_franka_sim_test(franka_example_generate_joint_position_motion SCENARIO ${_quiet}
    DRIVER_ARGS ${_shim} --sim-arg=--lockstep
                --expect "Finished moving to initial joint configuration"
                --expect "Finished motion, shutting down example"
                --metric "reflexes=eq:0" --metric "motions=eq:2"
                # the motion ends where it started: delta = pi/8 (1 - cos(pi/2.5 * 5 s)) = 0
                --q-end "0,-0.785398163,0,-2.356194490,0,1.570796327,0.785398163"
    CLIENT ${_examples}/generate_joint_position_motion {host})
  # generate_joint_velocity_motion: a 4 s joint velocity motion (the robot's velocity generator).
  ahqp_franka_sim_test(franka_example_generate_joint_velocity_motion SCENARIO ${_quiet}
    DRIVER_ARGS ${_shim} --sim-arg=--lockstep
                --expect "Finished motion, shutting down example"
                --metric "reflexes=eq:0" --metric "motions=eq:2"
    CLIENT ${_examples}/generate_joint_velocity_motion {host})
endif()

# The lift and disturbance scenarios through libfranka (`ahqp run --robot franka:127.0.0.1`
# against `ahqp franka-sim` with the same file) give the in-process figures: the lift within
# 2 mm, the same switches each within 20 ms (docs/franka.md states the tolerances and why), with
# libfranka's default 100 Hz low-pass on the torque command.
foreach(name lift disturbance)
  set(_file "${AHQP_SOURCE_DIR}/scenarios/${name}.yaml")
  if(name STREQUAL "lift")
    set(_figures --tolerance "lift_mm=2.0" --tolerance "drift_after_release_mm=1.0")
  else()
    set(_figures --tolerance "limit_violations=0")
  endif()
  ahqp_franka_sim_test(franka_run_${name} SCENARIO ${_file} TIMEOUT 200
    DRIVER_ARGS --sim-arg=--lockstep --inprocess --switch-tolerance 0.02 --tool-tolerance 2.0
                ${_figures} --metric "reflexes=eq:0" --metric "missed_commands=eq:0"
    CLIENT $<TARGET_FILE:ahqp_cli> run ${_file} --robot franka:{host} --out {out}/robot)
endforeach()
# --cutoff-frequency 1000 switches the filter off: then the run through libfranka is the
# in-process run (the robot adds exactly the g(q) the backend subtracted), to round-off; with the
# default 100 Hz it is not (the filter lags the command by ~1.6 ms).
set(_lift "${AHQP_SOURCE_DIR}/scenarios/lift.yaml")
ahqp_franka_sim_test(franka_run_lift_unfiltered SCENARIO ${_lift} TIMEOUT 200
  DRIVER_ARGS --sim-arg=--lockstep --inprocess --switch-tolerance 0.0005 --tool-tolerance 1e-6
              --tolerance "lift_mm=1e-6" --metric "reflexes=eq:0" --expect "torque filter off"
  CLIENT $<TARGET_FILE:ahqp_cli> run ${_lift} --robot franka:{host} --out {out}/robot
         --cutoff-frequency 1000)
# A grasping scenario: box filling holds item 2 from t = 0, releases it at 10.5 s, takes item 3 at
# 16 s and releases it at 26 s, all with payload: true. Each grasp ends the torque motion,
# setLoad tells the robot the object (0.2 kg, its centre of mass from the scene, relative to the
# flange), and the motion goes on: the simulated robot counts the setLoads on its clock, and the
# run matches the in-process one (tool within 2 mm at every tick, the same switches within 20 ms).
set(_box "${AHQP_SOURCE_DIR}/scenarios/box-filling.yaml")
ahqp_franka_sim_test(franka_run_box_filling_payload SCENARIO ${_box} TIMEOUT 200
  DRIVER_ARGS --sim-arg=--lockstep --inprocess --switch-tolerance 0.02 --tool-tolerance 2.0
              --metric "reflexes=eq:0" --metric "missed_commands=eq:0" --metric "loads=eq:5"
              --metric "loads.0.mass=eq:0" --metric "loads.1.mass=eq:0.2"
              --metric "loads.1.com.2=ge:0.10" --metric "loads.1.com.2=le:0.16"
              --metric "loads.2.mass=eq:0" --metric "loads.2.t=ge:10.5" --metric "loads.2.t=le:10.52"
              --metric "loads.3.mass=eq:0.2" --metric "loads.3.t=ge:16.0" --metric "loads.3.t=le:16.02"
              --metric "loads.4.mass=eq:0" --metric "loads.4.t=ge:26.0" --metric "loads.4.t=le:26.02"
  CLIENT $<TARGET_FILE:ahqp_cli> run ${_box} --robot franka:{host} --out {out}/robot)
# Bad --cutoff-frequency values are refused before connecting, naming the option and the range.
foreach(bad 0 -5 1000.5 nan abc 50Hz)
  add_test(NAME franka_run_cutoff_rejected_${bad}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.py --rc 1
            "--expect=--cutoff-frequency '${bad}': expected a frequency in \\(0, 1000\\] Hz"
            -- $<TARGET_FILE:ahqp_cli> run ${_lift} --robot franka:127.0.0.1 --out
            ${_out}/cutoff_rejected --cutoff-frequency=${bad})
  set_tests_properties(franka_run_cutoff_rejected_${bad} PROPERTIES LABELS franka TIMEOUT 60)
endforeach()
add_test(NAME franka_run_cutoff_needs_robot
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.py --rc 1
          "--expect=--cutoff-frequency needs --robot"
          -- $<TARGET_FILE:ahqp_cli> run ${_lift} --out ${_out}/cutoff_needs_robot
          --cutoff-frequency 50)
set_tests_properties(franka_run_cutoff_needs_robot PROPERTIES LABELS franka TIMEOUT 60)

# Faults: each run ends in its documented stop (docs/franka.md), `ahqp run` exits 2 with the
# reason, and the simulated robot saw no non-finite torque (that would be a tau_j_range reflex).
set(_run_lift $<TARGET_FILE:ahqp_cli> run ${_lift} --robot franka:{host} --out {out}/robot)
# 25 commands dropped in a row at 2 s: the robot's communication reflex after 20.
ahqp_franka_sim_test(franka_fault_dropped_commands SCENARIO ${_lift}
  DRIVER_ARGS --sim-arg=--lockstep --sim-arg=--drop-commands=2000:25 --client-rc 2
              --expect "the robot stopped the motion: .*communication_constraints_violation"
              --metric "reflexes=eq:1" --metric "max_missed_in_row=eq:20"
              --sim-expect "reflex t=2\\.02[0-9] s .*communication_constraints_violation"
  CLIENT ${_run_lift})
# No state for 1.5 s at 2 s: libfranka's 1 s UDP timeout ends the control loop; the robot, without
# commands meanwhile, stops itself with the communication reflex.
ahqp_franka_sim_test(franka_fault_delayed_state SCENARIO ${_lift}
  DRIVER_ARGS --sim-arg=--lockstep --sim-arg=--delay-state=2000:1500 --client-rc 2
              --expect "connection to the robot lost: libfranka: UDP receive: Timeout"
              --sim-expect "communication_constraints_violation"
  CLIENT ${_run_lift})
# The same with --error-recovery: after the reflex the backend recovers the robot (the simulated
# robot counts one automatic error recovery out of its reflex mode).
ahqp_franka_sim_test(franka_fault_dropped_commands_recovered SCENARIO ${_lift}
  DRIVER_ARGS --sim-arg=--lockstep --sim-arg=--drop-commands=2000:25 --client-rc 2
              --expect "(?s)communication_constraints_violation.*automatic error recovery done"
              --metric "reflexes=eq:1" --metric "automatic_error_recoveries=eq:1"
  CLIENT ${_run_lift} --error-recovery)
# A NaN in the measured q at 2 s: the backend stops (rate-limited zero torque, motion finished);
# nothing non-finite reaches the robot.
ahqp_franka_sim_test(franka_fault_nan_state SCENARIO ${_lift}
  DRIVER_ARGS --sim-arg=--lockstep --sim-arg=--nan-state=2000 --client-rc 2
              --expect "non-finite robot state at t = 2\\.000 s"
              --metric "reflexes=eq:0" --metric "motions=eq:1"
  CLIENT ${_run_lift})
if(AHQP_LIBFRANKA_EXAMPLES_DIR)
  # Out of scope, answered as documented: a Cartesian motion generator is refused, and so is the
  # model library that franka::Robot::loadModel() downloads.
  ahqp_franka_sim_test(franka_example_cartesian_refused SCENARIO ${_quiet}
    DRIVER_ARGS ${_shim} --sim-arg=--lockstep --client-rc 255
                --expect "Finished moving to initial joint configuration"
                --expect "Move command rejected: command not possible in the current mode"
                --metric "motions=eq:1"
    CLIENT ${_examples}/generate_cartesian_pose_motion {host})
  # The collision reflex, judged by libfranka's communication_test: it sets 20-25 N thresholds,
  # and the disturbance scenario's first push (30 N along x, 1 s into the torque loop) trips them.
  ahqp_franka_sim_test(franka_example_collision_reflex
    SCENARIO "${AHQP_SOURCE_DIR}/scenarios/disturbance.yaml"
    DRIVER_ARGS ${_shim} --sim-arg=--lockstep --client-rc 255
                --expect "motion aborted by reflex! \\[\"cartesian_reflex\"\\]"
                --metric "reflexes=eq:1" --sim-expect "reflex t=1\\.[0-9]* s .*cartesian_reflex"
    CLIENT ${_examples}/communication_test {host})
  ahqp_franka_sim_test(franka_example_model_refused SCENARIO ${_quiet}
    DRIVER_ARGS ${_shim} --sim-arg=--lockstep
                --expect "Server reports error when loading model library"
    CLIENT ${_examples}/joint_impedance_control {host})
  # The other examples that use the model library end the same way, before any motion (their own
  # exit status: print_joint_poses returns -1, the two controllers catch and return 0).
  foreach(example print_joint_poses force_control cartesian_impedance_control)
    if(example STREQUAL "print_joint_poses")
      set(_rc 255)
    else()
      set(_rc 0)
    endif()
    ahqp_franka_sim_test(franka_example_${example}_model_refused SCENARIO ${_quiet}
      DRIVER_ARGS ${_shim} --sim-arg=--lockstep --client-rc ${_rc}
                  --expect "Server reports error when loading model library"
                  --metric "motions=eq:0" --metric "reflexes=eq:0"
      CLIENT ${_examples}/${example} {host})
  endforeach()
  # The other Cartesian generators (velocity, pose with the elbow): the move to the start runs,
  # then the Cartesian motion is refused.
  foreach(example generate_cartesian_velocity_motion generate_elbow_motion)
    ahqp_franka_sim_test(franka_example_${example}_refused SCENARIO ${_quiet}
      DRIVER_ARGS ${_shim} --sim-arg=--lockstep --client-rc 255
                  --expect "Finished moving to initial joint configuration"
                  --expect "Move command rejected: command not possible in the current mode"
                  --metric "motions=eq:1" --metric "reflexes=eq:0"
      CLIENT ${_examples}/${example} {host})
  endforeach()
  # generate_consecutive_motions: the move to the start, then five 8 s joint velocity motions of
  # joint 3 (each ends where it started), with libfranka's 10 N·m / 10 N thresholds: no reflex.
  ahqp_franka_sim_test(franka_example_generate_consecutive_motions SCENARIO ${_quiet}
    DRIVER_ARGS ${_shim} --sim-arg=--lockstep
                --expect "Finished moving to initial joint configuration"
                --expect "(?s)(Finished motion\..*){5}Finished\."
                --reject "Running error recovery" --metric "reflexes=eq:0" --metric "motions=eq:6"
                --q-end "0,-0.785398163,0,-2.356194490,0,1.570796327,0.785398163"
    CLIENT ${_examples}/generate_consecutive_motions {host})
  # motion_with_control: a joint velocity generator on joint 4 and the example's own PD torque
  # controller on q_d (the external controller beside a generator): joint 4 moves by the
  # integral of its velocity profile, sum_k v_k dt = 1.000 rad (1 s sin^2 ramp to 0.5 rad/s,
  # 1 s at 0.5 rad/s, 1 s down), the PD's other joints stay (0.01 rad).
  ahqp_franka_sim_test(franka_example_motion_with_control SCENARIO ${_quiet}
    DRIVER_ARGS ${_shim} --sim-arg=--lockstep
                --expect "Finished moving to initial joint configuration"
                --reject "aborted" --metric "reflexes=eq:0" --metric "motions=eq:2"
                --q-end "0,-0.785398163,0,-1.356194490,0,1.570796327,0.785398163"
    CLIENT ${_examples}/motion_with_control {host})
  # joint_point_to_point_motion: examples_common's MotionGenerator to a goal given on the command
  # line, at speed factor 0.3.
  ahqp_franka_sim_test(franka_example_joint_point_to_point_motion SCENARIO ${_quiet}
    DRIVER_ARGS ${_shim} --sim-arg=--lockstep --expect "Motion finished"
                --metric "reflexes=eq:0" --metric "motions=eq:1"
                --q-end "0.2,-0.5,0.1,-2.2,0.1,1.8,0.6"
    CLIENT ${_examples}/joint_point_to_point_motion {host} 0.2 -0.5 0.1 -2.2 0.1 1.8 0.6 0.3)
endif()

# The robot's reflexes, each provoked by ahqp_franka_reflex_client: libfranka's ControlException
# names the reflex, the state's errors carry it, automaticErrorRecovery() clears them and the
# robot takes a motion again. Thresholds: Franka's "Limits for Panda" (docs/franka.md).
set(_reflex $<TARGET_FILE:ahqp_franka_reflex_client> {host})
set(_recovered --expect "after automaticErrorRecovery: robot_mode .Idle., current_errors \\[\\]"
               --expect "motion after recovery finished" --metric "automatic_error_recoveries=eq:1")
# A 1.5 N·m step in one tick (1500 N·m/s) without libfranka's rate limiter.
ahqp_franka_sim_test(franka_reflex_torque_discontinuity SCENARIO ${_quiet}
  DRIVER_ARGS --sim-arg=--lockstep
              --expect "ControlException after 0\\.1[0-9]* s: .*motion aborted by reflex! \\[\"controller_torque_discontinuity\"\\]"
              --expect "after the motion: robot_mode .Reflex., current_errors \\[\"controller_torque_discontinuity\"\\]"
              ${_recovered} --metric "reflexes=eq:1"
  CLIENT ${_reflex} torque-step 1.5)
# Just above the documented 1000 N·m/s (1.0005 N·m in 1 ms) trips it too; libfranka's limitRate
# keeps 1e-3 below it (kMaxTorqueRate = 1000 - kLimitEps).
ahqp_franka_sim_test(franka_reflex_torque_discontinuity_at_the_limit SCENARIO ${_quiet}
  DRIVER_ARGS --sim-arg=--lockstep
              --expect "motion aborted by reflex! \\[\"controller_torque_discontinuity\"\\]"
              ${_recovered} --metric "reflexes=eq:1"
  CLIENT ${_reflex} torque-step 1.0005)
# A spring pulling joint 7 slowly past q_max = 2.8973 rad.
ahqp_franka_sim_test(franka_reflex_joint_position_limit SCENARIO ${_quiet}
  DRIVER_ARGS --sim-arg=--lockstep
              --expect "motion aborted by reflex! \\[\"joint_position_limits_violation\"\\]"
              --expect "last logged state: .* q7 2\\.89[0-9]*"
              ${_recovered} --metric "reflexes=eq:1"
  CLIENT ${_reflex} position-limit)
# 4 N·m on joint 7: past dq_max = 2.61 rad/s after about 0.1 s.
ahqp_franka_sim_test(franka_reflex_joint_velocity_limit SCENARIO ${_quiet}
  DRIVER_ARGS --sim-arg=--lockstep
              --expect "motion aborted by reflex! \\[\"joint_velocity_violation\"\\]"
              --expect "last logged state: .* dq7 2\\.6[1-4]"
              ${_recovered} --metric "reflexes=eq:1"
  CLIENT ${_reflex} velocity-limit)
# The disturbance scenario's first push (30 N along x at 1 s): above a 20 N force threshold the
# Cartesian reflex; with the force thresholds out of the way, above 5 N·m joint thresholds the
# joint reflex (measured: joint 6's external torque passes 5 N·m first). The collision flags
# name the component or the joints that tripped (not joint 7: the push acts at a point on its
# axis), and the recovery clears them.
set(_disturbance "${AHQP_SOURCE_DIR}/scenarios/disturbance.yaml")
ahqp_franka_sim_test(franka_reflex_cartesian_collision SCENARIO ${_disturbance}
  DRIVER_ARGS --sim-arg=--lockstep
              --expect "ControlException after 1\\.0[0-9]* s: .*\\[\"cartesian_reflex\"\\]"
              --expect "after the motion: .*cartesian_collision \\[1,0,0,0,0,0\\]"
              ${_recovered} --metric "reflexes=eq:1"
  CLIENT ${_reflex} hold 20 100)
ahqp_franka_sim_test(franka_reflex_joint_collision SCENARIO ${_disturbance}
  DRIVER_ARGS --sim-arg=--lockstep
              --expect "ControlException after 1\\.0[0-9]* s: .*\\[\"joint_reflex\"\\]"
              --expect "after the motion: .*joint_collision .[01,]*1[01,]*,0[^,]"
              ${_recovered} --metric "reflexes=eq:1"
  CLIENT ${_reflex} hold 1000 5)
# setLoad is applied to the robot's gravity term: announcing 0.3 kg (0.1 m along the flange's z)
# that the arm does not carry makes the robot add its weight, so the free arm (zero torque) rises
# (measured 38.6 mm in 0.3 s); with 0 kg it stays (measured 0 mm).
ahqp_franka_sim_test(franka_sim_setload_adds_gravity SCENARIO ${_quiet}
  DRIVER_ARGS --sim-arg=--lockstep --expect "m_load 0\\.3, F_x_Cload z 0\\.1"
              --expect "tool z moved [1-9][0-9]\\.[0-9]* mm" --metric "reflexes=eq:0"
              --metric "loads=eq:1" --metric "loads.0.mass=eq:0.3"
  CLIENT ${_reflex} load 0.3)
ahqp_franka_sim_test(franka_sim_setload_zero_stays SCENARIO ${_quiet}
  DRIVER_ARGS --sim-arg=--lockstep --expect "tool z moved -?0(\\.0[0-9]*)?(e-[0-9]+)? mm"
              --metric "reflexes=eq:0"
  CLIENT ${_reflex} load 0)
