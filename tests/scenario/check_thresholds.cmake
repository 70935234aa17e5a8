# Runs a shipped scenario at full length (with its baseline) and checks metrics.json against the
# thresholds of issue 5. NAME selects the scenario's thresholds. With MASS_SCALE (the 7 link mass
# factors, comma-separated) and/or FRICTION (ON: the identified joint friction), the scenario is
# first copied into WORK with those plant perturbations added (issue 6: the figures hold with
# ±20 % link masses and friction) and its relative paths made absolute. Issue 12.4: PAYLOAD (kg,
# an unknown load at 50 mm from the flange the controller is not told of) and FRICTIONLOSS (N·m of
# dry friction on every joint, MuJoCo's frictionloss) perturb the plant as well; MODEL_ERROR (ON)
# checks that the model error is absorbed: no switch before the first touch, the tool held within
# 5 mm, no sinking after the release (5 mm).
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(run_file "${SCENARIO}")
if(DEFINED MASS_SCALE OR FRICTION OR DEFINED NOISE_Q OR DEFINED PAYLOAD OR DEFINED FRICTIONLOSS
   OR DEFINED HAND_STIFFNESS)
  file(READ "${SCENARIO}" text)
  get_filename_component(dir "${SCENARIO}" DIRECTORY)
  string(REPLACE ": ../" ": ${dir}/../" text "${text}")
  set(perturbation "")
  if(FRICTION)
    string(APPEND perturbation "  gaz_friction: true\n")
  endif()
  if(DEFINED NOISE_Q)
    # The scenario's own one-line noise entry gives way (a key may appear once).
    string(REGEX REPLACE "\n  noise:[^\n]*" "" text "${text}")
    string(APPEND perturbation "  noise: {q_stddev: ${NOISE_Q}, dq_stddev: ${NOISE_DQ}}\n")
  endif()
  if(DEFINED MASS_SCALE)
    string(APPEND perturbation "  link_mass_scale: [${MASS_SCALE}]\n")
  endif()
  if(DEFINED PAYLOAD)
    string(APPEND perturbation "  payload: {mass: ${PAYLOAD}, com: [0, 0, 0.05]}\n")
  endif()
  if(DEFINED FRICTIONLOSS)
    set(_f "${FRICTIONLOSS}")
    string(APPEND perturbation "  frictionloss: [${_f}, ${_f}, ${_f}, ${_f}, ${_f}, ${_f}, ${_f}]\n")
  endif()
  if(DEFINED HAND_STIFFNESS)
    # Issue 12.2: another person's arm (the hand's spring, N/m).
    string(REGEX REPLACE "\n  stiffness: [0-9.]+\n" "\n  stiffness: ${HAND_STIFFNESS}\n" text "${text}")
  endif()
  string(REGEX REPLACE "\nplant:\n" "\nplant:\n${perturbation}" perturbed "${text}")
  if(perturbed STREQUAL text AND NOT perturbation STREQUAL "")
    message(FATAL_ERROR "${SCENARIO}: no 'plant:' section to perturb")
  endif()
  set(run_file "${WORK}/${NAME}-perturbed.yaml")
  file(WRITE "${run_file}" "${perturbed}")
endif()
execute_process(COMMAND "${AHQP}" run "${run_file}" --out "${WORK}/out" --baseline RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
# Exit 5 is "the torque was saturated or rate-limited": with ALLOW_RATE_LIMITED the figures below
# judge that (tau_saturated_ticks must still be 0).
if(NOT rc EQUAL 0 AND NOT (ALLOW_RATE_LIMITED AND rc EQUAL 5))
  message(FATAL_ERROR "ahqp run failed (${rc}): ${err}")
endif()
file(READ "${WORK}/out/metrics.json" metrics)
set(failures "")

function(expect key op bound)
  string(JSON value ERROR_VARIABLE error GET "${metrics}" ${key})  # key may be "name;index"
  if(error)
    set(failures "${failures}\n  ${key}: missing" PARENT_SCOPE)
    return()
  endif()
  set(ok FALSE)
  if(value STREQUAL "null" OR value STREQUAL "")
    set(ok FALSE)
  elseif(op STREQUAL "LE" AND NOT value GREATER bound)
    set(ok TRUE)
  elseif(op STREQUAL "GE" AND NOT value LESS bound)
    set(ok TRUE)
  elseif(op STREQUAL "EQ" AND NOT value LESS bound AND NOT value GREATER bound)
    set(ok TRUE)
  elseif(op STREQUAL "IS" AND value STREQUAL bound)
    set(ok TRUE)
  endif()
  message(STATUS "${key} = ${value} (${op} ${bound})")
  if(NOT ok)
    set(failures "${failures}\n  ${key} = ${value}, expected ${op} ${bound}" PARENT_SCOPE)
  endif()
endfunction()

expect(max_limit_violation EQ 0)
expect(tau_saturated_ticks EQ 0)
# With measurement noise (or stiffer gains against a rectangular pull) the output's rate limiter
# engages on K_qd times the noisy q̇ (or the step's damping torque): an output guard, not a
# reference limit; ALLOW_RATE_LIMITED skips that figure.
if(NOT ALLOW_RATE_LIMITED)
  expect(rate_limited_ticks EQ 0)
endif()
# Issue 12.6: no one-tick jump of the reference velocity at a switch (main: ẋ_d jumps 3.5 mm/s in
# a tick and q̇_d's second difference sits on the jerk limit, q⃛_max Δt² = 5e-3 rad/s): at most
# 1 mm/s and half the smallest joint's jerk step (3750 rad/s³ · Δt² / 2). Not with measurement
# noise, whose own tick-to-tick change is of that size.
if(NOT DEFINED NOISE_Q)
  expect(switch_xdot_d_jump_mps LE 0.001)
  expect(switch_dq_d_jump_radps LE 0.001875)
  # and at every target change (box-filling with the first-order target filter: 2.3 mm/s and
  # q̇_d on the jerk limit; the scenarios' default is now the two-stage filter).
  expect(target_xdot_d_jump_mps LE 0.001)
  expect(target_dq_d_jump_radps LE 0.001875)
endif()
# Issue 11.2: noise must not walk the null space while the pose is held.
if(DEFINED NOISE_Q OR NAME STREQUAL "hold")
  expect(held_joint_wander_rad LE 0.05)
endif()
expect(completed IS ON)
if(MODEL_ERROR)
  expect(switches_before_touch EQ 0)
  expect(hold_error_mm LE 5)
  expect(sink_after_release_mm LE 5)
endif()
# Issue 12.3: a slow pull switches within the fast pull's force envelope and leaves little held.
if(NAME STREQUAL "lift-slow")
  expect(switch_force_N LE 27)
  expect(human_force_held_N LE 5)
  expect(switches_before_touch EQ 0)
endif()
if(NAME STREQUAL "lift")
  expect(lift_mm GE 70)
  expect(lift_mm LE 90)
  expect(tau_reduction GE 0.8)
  expect(drift_after_release_mm LE 5)
  expect(human_force_ratio GE 5)
  # Issue 12.2: the person holds at most 5 N at the end (CHECK_HELD: the shipped lifts; the
  # perturbed ones hold 5.1-7.4 N with the default joint yield) and moves along the pull
  # (CHECK_LATERAL: <= 2 mm across it; with the Cartesian admittance only, which is opt-in).
  if(CHECK_HELD)
    expect(held_force_end_N LE 5)
  endif()
  if(CHECK_LATERAL)
    expect(lift_lateral_drift_mm LE 2)
  endif()
elseif(NAME STREQUAL "lift-pull")
  # Issue 12.2 with another hand: along the pull, little held at the end.
  expect(held_force_end_N LE 5)
  expect(lift_lateral_drift_mm LE 2)
  expect(drift_after_release_mm LE 5)
elseif(NAME STREQUAL "guidance")
  # Issue 12.1: light guidance by a person who eases off, hand force not capped.
  expect(guidance_force_mean_N LE 15)
  expect(guidance_force_peak_N LE 35)
  expect(guidance_speed_mean_mps GE 0.08)
  expect(held_force_end_N LE 5)
elseif(NAME STREQUAL "reach-interrupted")
  expect(final_to_release_mm LE 20)
  expect(path_saving_mm GE 300)
  expect(tau_reduction GE 0.8)
  expect(drift_after_release_mm LE 5)
elseif(NAME STREQUAL "disturbance" OR NAME STREQUAL "disturbance-stiff"
       OR NAME STREQUAL "disturbance-soft" OR NAME STREQUAL "disturbance-payload")
  expect(switched IS OFF)
  expect(return_error_mm LE 2)
  expect(x_d_shift_mm LE 1)
  expect(pull_switched IS ON)
  expect(pull_switch_delay_s LE 0.5)
elseif(NAME STREQUAL "reach-box")
  expect(max_box_violation_mm LE 0.1)
elseif(NAME STREQUAL "box-filling")
  expect(items_lost EQ 0)
  expect(items_placed EQ 3)
  expect(peak_contact_force_N LE 60)
  string(JSON gap_count LENGTH "${metrics}" gaps_after_mm)
  math(EXPR last "${gap_count} - 1")
  foreach(i RANGE ${last})
    expect("gaps_after_mm;${i}" LE 5)
  endforeach()
endif()
if(failures)
  message(FATAL_ERROR "${NAME}: thresholds not met:${failures}")
endif()
