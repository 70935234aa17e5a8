find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)
if(NOT TARGET ahqp::scenario)
  return()
endif()

set(_scenario_test_definitions AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}"
    AHQP_SCENARIO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

add_executable(test_scenario_file test_scenario_file.cpp)
target_link_libraries(test_scenario_file PRIVATE ahqp::scenario ahqp::io GTest::gtest_main)
target_compile_definitions(test_scenario_file PRIVATE ${_scenario_test_definitions})
gtest_discover_tests(test_scenario_file)

add_executable(test_scenario_run test_scenario_run.cpp)
target_link_libraries(test_scenario_run PRIVATE ahqp::scenario nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(test_scenario_run PRIVATE ${_scenario_test_definitions})
gtest_discover_tests(test_scenario_run PROPERTIES TIMEOUT 300)

# Issue 13.4: no MuJoCo outside robot, sim and render (the scenario layer reaches the simulator
# through sim::MujocoPlant only). A grep of the sources; it checks on the plant that it can fail.
add_test(NAME scenario_no_mujoco
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${AHQP_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_mujoco.cmake)

# A test that runs a CMake script against the command line: NAME SCRIPT SCENARIO WORK [-Dvar=...].
function(ahqp_scenario_script_test name script scenario work)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DAHQP=$<TARGET_FILE:ahqp_cli> -DSCENARIO=${scenario}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${work} ${ARGN}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/${script})
endfunction()

if(TARGET ahqp_cli)
  # The command line: `ahqp check` passes an unedited log and flags one edited to break a limit.
  ahqp_scenario_script_test(scenario_cli_check check_cli.cmake
                            ${CMAKE_CURRENT_SOURCE_DIR}/data/short_push.yaml cli_check)
  set_tests_properties(scenario_cli_check PROPERTIES TIMEOUT 300)

  # Issue 11 items 5 and 6: exit codes of `ahqp run`, stale outputs, `ahqp check`'s time column.
  ahqp_scenario_script_test(scenario_cli_exit_codes check_exit_codes.cmake
                            ${CMAKE_CURRENT_SOURCE_DIR}/data/short_push.yaml exit_codes
                            -DOVERLOAD=${CMAKE_CURRENT_SOURCE_DIR}/data/overload.yaml)
  set_tests_properties(scenario_cli_exit_codes PROPERTIES TIMEOUT 300)

  # Issue 6: same scenario and seed, two processes, byte-identical log.csv.
  ahqp_scenario_script_test(scenario_cli_deterministic check_deterministic.cmake
                            ${CMAKE_CURRENT_SOURCE_DIR}/data/short_push.yaml deterministic)
  set_tests_properties(scenario_cli_deterministic PROPERTIES TIMEOUT 300)

  # The shipped scenarios at full length against the issue's thresholds (label `scenario`).
  foreach(name lift disturbance reach-box reach-interrupted box-filling)
    if(EXISTS "${AHQP_SOURCE_DIR}/scenarios/${name}.yaml")
      ahqp_scenario_script_test(scenario_full_${name} check_thresholds.cmake
                                ${AHQP_SOURCE_DIR}/scenarios/${name}.yaml full_${name}
                                -DNAME=${name} -DCHECK_HELD=ON)
      set_tests_properties(scenario_full_${name} PROPERTIES LABELS scenario TIMEOUT 600)
    endif()
  endforeach()

  # Issue 13: the KUKA LBR iiwa 14's scenarios (scenarios/iiwa14/) meet the Panda's thresholds.
  foreach(name lift disturbance reach-box reach-interrupted)
    ahqp_scenario_script_test(scenario_iiwa14_${name} check_thresholds.cmake
                              ${AHQP_SOURCE_DIR}/scenarios/iiwa14/${name}.yaml iiwa14_${name}
                              -DNAME=${name})
    set_tests_properties(scenario_iiwa14_${name} PROPERTIES LABELS scenario TIMEOUT 600)
  endforeach()
  # and with its link masses off by ±20 % (alternating); no friction: the folder has no model.
  foreach(name lift disturbance)
    ahqp_scenario_script_test(scenario_iiwa14_perturbed_${name}_mixed check_thresholds.cmake
                              ${AHQP_SOURCE_DIR}/scenarios/iiwa14/${name}.yaml
                              iiwa14_perturbed_${name} -DNAME=${name}
                              "-DMASS_SCALE=1.2, 0.8, 1.2, 0.8, 1.2, 0.8, 1.2")
    set_tests_properties(scenario_iiwa14_perturbed_${name}_mixed PROPERTIES LABELS scenario
                         TIMEOUT 600)
  endforeach()

  # Issue 6: lift and disturbance meet the same figures with the identified joint friction and
  # link masses off by ±20 % (all lighter, all heavier, alternating).
  set(_mass_light "0.8, 0.8, 0.8, 0.8, 0.8, 0.8, 0.8")
  set(_mass_heavy "1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2")
  set(_mass_mixed "1.2, 0.8, 1.2, 0.8, 1.2, 0.8, 1.2")
  foreach(name lift disturbance)
    foreach(variant light heavy mixed)
      set(_test scenario_perturbed_${name}_${variant}_friction)
      ahqp_scenario_script_test(${_test} check_thresholds.cmake
                                ${AHQP_SOURCE_DIR}/scenarios/${name}.yaml
                                perturbed_${name}_${variant} -DNAME=${name}
                                "-DMASS_SCALE=${_mass_${variant}}" -DFRICTION=ON)
      set_tests_properties(${_test} PROPERTIES LABELS scenario TIMEOUT 600)
    endforeach()
  endforeach()
endif()

if(TARGET ahqp_cli)
  # Issue 11.8: peak RSS of `ahqp run` (a child process) at most 200 MB, the same for 40 s and
  # 120 s (the run keeps at most 30000 rows; beyond that its memory must not grow).
  add_executable(test_run_memory test_run_memory.cpp)
  target_link_libraries(test_run_memory PRIVATE GTest::gtest_main)
  target_compile_definitions(test_run_memory PRIVATE ${_scenario_test_definitions}
                             AHQP_CLI="$<TARGET_FILE:ahqp_cli>")
  add_dependencies(test_run_memory ahqp_cli)
  gtest_discover_tests(test_run_memory PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
  # Issue 12.1: a person who eases off guides the tool along a path (scenarios/panda/guidance.yaml).
  ahqp_scenario_script_test(scenario_guidance_panda check_thresholds.cmake
                            ${AHQP_SOURCE_DIR}/scenarios/panda/guidance.yaml guidance_panda
                            -DNAME=guidance)
  # Issue 12.7: the same person with a softer and a stiffer arm (max_push: the force they wait at
  # does not follow the stiffness; with max_lag 0.05 m a 250 N/m arm waited at 12.5 N and the
  # robot never yielded, a 1000 N/m one pushed 47.6 N).
  foreach(k 250 1000)
    ahqp_scenario_script_test(scenario_guidance_panda_hand${k} check_thresholds.cmake
                              ${AHQP_SOURCE_DIR}/scenarios/panda/guidance.yaml guidance_panda_${k}
                              -DNAME=guidance -DHAND_STIFFNESS=${k}.0)
  endforeach()
  set_tests_properties(scenario_guidance_panda scenario_guidance_panda_hand250
                       scenario_guidance_panda_hand1000
                       PROPERTIES LABELS scenario TIMEOUT 600)
endif()

# Off-nominal runs of the shipped scenarios, edited (issue 11): hard pushes and hands, every stack,
# start states outside the ranges or the box.
add_executable(test_scenario_safety test_scenario_safety.cpp)
target_link_libraries(test_scenario_safety PRIVATE ahqp::scenario nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(test_scenario_safety PRIVATE ${_scenario_test_definitions})
gtest_discover_tests(test_scenario_safety PROPERTIES TIMEOUT 600)

if(TARGET ahqp_cli)
  # Issue 11.2: measurement noise (1 mrad on q, 10 mrad/s on q̇) must not walk the null space
  # while the pose is held (≤ 0.05 rad) nor break a commanded limit: the shipped hold-noise
  # scenario, and disturbance and lift with the same noise (their envelopes hold too).
  ahqp_scenario_script_test(scenario_noise_hold check_thresholds.cmake
                            ${AHQP_SOURCE_DIR}/scenarios/hold-noise.yaml noise_hold -DNAME=hold
                            -DALLOW_RATE_LIMITED=ON)
  foreach(name disturbance lift)
    ahqp_scenario_script_test(scenario_noise_${name} check_thresholds.cmake
                              ${AHQP_SOURCE_DIR}/scenarios/${name}.yaml noise_${name}
                              -DNAME=${name} -DNOISE_Q=1.0e-3 -DNOISE_DQ=1.0e-2
                              -DALLOW_RATE_LIMITED=ON)
  endforeach()
  # Issue 12.5: the switching envelope (short pushes rejected, a 20 N pull switches within
  # 0.5 s) with half and three times libfranka's joint stiffness.
  foreach(name disturbance-stiff disturbance-soft disturbance-payload)
    ahqp_scenario_script_test(scenario_gains_${name} check_thresholds.cmake
                              ${AHQP_SOURCE_DIR}/scenarios/${name}.yaml gains_${name}
                              -DNAME=${name} -DALLOW_RATE_LIMITED=ON)
  endforeach()
  set_tests_properties(scenario_noise_hold scenario_noise_disturbance scenario_noise_lift
                       scenario_gains_disturbance-stiff scenario_gains_disturbance-soft
                       scenario_gains_disturbance-payload
                       PROPERTIES LABELS scenario TIMEOUT 600)
endif()

if(TARGET ahqp_cli)
  # Issue 12.4: model errors are absorbed (gravity-error estimate, friction weighting): no switch
  # before the first touch, the tool held within 5 mm, no sinking after the release (MODEL_ERROR;
  # NAME model-error: the lift envelope itself is not claimed with these errors). Each failed on
  # main 581aad6. Issue 12.3: a slow pull (lift-slow.yaml) switches within the fast pull's force
  # envelope and leaves ≤ 5 N held.
  set(_mass_half "0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5")
  set(_mass_and_half "1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5")
  ahqp_scenario_script_test(scenario_model_error_disturbance_payload3 check_thresholds.cmake
                            ${AHQP_SOURCE_DIR}/scenarios/disturbance.yaml me_dist_payload3
                            -DNAME=disturbance -DPAYLOAD=3.0 -DMODEL_ERROR=ON
                            -DALLOW_RATE_LIMITED=ON)
  ahqp_scenario_script_test(scenario_model_error_lift_mass05 check_thresholds.cmake
                            ${AHQP_SOURCE_DIR}/scenarios/lift.yaml me_lift_mass05 -DNAME=model-error
                            "-DMASS_SCALE=${_mass_half}" -DMODEL_ERROR=ON -DALLOW_RATE_LIMITED=ON)
  # Masses x1.5 and x0.7, and the identified (Gaz) friction: the lift envelope as well (70-90 mm,
  # tau reduction, drift, force ratio) and <= 5 N held at the end.
  ahqp_scenario_script_test(scenario_model_error_lift_mass15 check_thresholds.cmake
                            ${AHQP_SOURCE_DIR}/scenarios/lift.yaml me_lift_mass15 -DNAME=lift
                            "-DMASS_SCALE=${_mass_and_half}" -DMODEL_ERROR=ON -DCHECK_HELD=ON)
  ahqp_scenario_script_test(scenario_model_error_lift_mass07 check_thresholds.cmake
                            ${AHQP_SOURCE_DIR}/scenarios/lift.yaml me_lift_mass07 -DNAME=lift
                            "-DMASS_SCALE=0.7, 0.7, 0.7, 0.7, 0.7, 0.7, 0.7" -DMODEL_ERROR=ON
                            -DCHECK_HELD=ON)
  ahqp_scenario_script_test(scenario_model_error_lift_gaz check_thresholds.cmake
                            ${AHQP_SOURCE_DIR}/scenarios/lift.yaml me_lift_gaz -DNAME=lift
                            -DFRICTION=ON -DMODEL_ERROR=ON -DCHECK_HELD=ON)
  # Combinations: an unknown 2 kg payload with 0.5 N·m of dry friction on every joint.
  ahqp_scenario_script_test(scenario_model_error_lift_payload2_friction05 check_thresholds.cmake
                            ${AHQP_SOURCE_DIR}/scenarios/lift.yaml me_lift_p2f05
                            -DNAME=model-error -DPAYLOAD=2.0 -DFRICTIONLOSS=0.5 -DMODEL_ERROR=ON)
  ahqp_scenario_script_test(scenario_model_error_disturbance_payload2_friction05
                            check_thresholds.cmake ${AHQP_SOURCE_DIR}/scenarios/disturbance.yaml
                            me_dist_p2f05 -DNAME=disturbance -DPAYLOAD=2.0 -DFRICTIONLOSS=0.5
                            -DMODEL_ERROR=ON -DALLOW_RATE_LIMITED=ON)
  ahqp_scenario_script_test(scenario_model_error_lift_friction1 check_thresholds.cmake
                            ${AHQP_SOURCE_DIR}/scenarios/lift.yaml me_lift_friction1
                            -DNAME=model-error -DFRICTIONLOSS=1.0 -DMODEL_ERROR=ON
                            -DALLOW_RATE_LIMITED=ON)
  ahqp_scenario_script_test(scenario_slow_pull check_thresholds.cmake
                            ${AHQP_SOURCE_DIR}/scenarios/lift-slow.yaml slow_pull -DNAME=lift-slow)
  set_tests_properties(scenario_model_error_disturbance_payload3 scenario_model_error_lift_mass05
                       scenario_model_error_lift_mass15 scenario_model_error_lift_friction1
                       scenario_model_error_lift_mass07 scenario_model_error_lift_gaz
                       scenario_model_error_lift_payload2_friction05
                       scenario_model_error_disturbance_payload2_friction05
                       scenario_slow_pull PROPERTIES LABELS scenario TIMEOUT 600)
endif()
