# `ahqp run` a short scenario, then `ahqp check` its log: the unedited log passes, a copy with one
# commanded joint reference moved outside its range is flagged with the tick, joint and quantity.
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${AHQP}" run "${SCENARIO}" --out "${WORK}/run" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ahqp run failed (${rc}): ${out} ${err}")
endif()

# `ahqp check LOG` into `out`; it must succeed.
function(check_log log what)
  execute_process(COMMAND "${AHQP}" check "${log}" RESULT_VARIABLE rc OUTPUT_VARIABLE json
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ahqp check failed on the ${what} log (${rc}): ${err}")
  endif()
  set(out "${json}" PARENT_SCOPE)
endfunction()

check_log("${WORK}/run/log.csv" unedited)
string(JSON count GET "${out}" violation_count)
string(JSON ticks GET "${out}" ticks)
if(NOT count EQUAL 0 OR NOT ticks EQUAL 1500)
  message(FATAL_ERROR "unedited log: expected 1500 ticks and no violation, got: ${out}")
endif()

# Row 101 (tick 100): q_d_4 (the 2 + 2*7 + 4 = 20th field) set to 0.5 rad, above joint4's upper
# limit (-0.0698 rad, models/panda/panda.xml).
file(STRINGS "${WORK}/run/log.csv" lines)
list(GET lines 101 row)
string(REPEAT "[^,]*," 19 fields)  # CMake's regular expressions have no {n}
string(REGEX REPLACE "^(${fields})[^,]*" "\\10.5" edited "${row}")
if(edited STREQUAL row)
  message(FATAL_ERROR "could not edit row 101: ${row}")
endif()
list(REMOVE_AT lines 101)
list(INSERT lines 101 "${edited}")
list(JOIN lines "\n" text)
file(WRITE "${WORK}/edited.csv" "${text}\n")

check_log("${WORK}/edited.csv" edited)
string(JSON count GET "${out}" violation_count)
if(count LESS 1)
  message(FATAL_ERROR "the edited log was not flagged: ${out}")
endif()
string(JSON tick GET "${out}" violations 0 tick)
string(JSON joint GET "${out}" violations 0 joint)
string(JSON quantity GET "${out}" violations 0 quantity)
string(JSON excess GET "${out}" max_excess)
if(NOT tick EQUAL 100 OR NOT joint EQUAL 3 OR NOT quantity STREQUAL "q_d" OR excess LESS_EQUAL 0)
  message(FATAL_ERROR "expected a q_d violation of joint index 3 at tick 100, got: ${out}")
endif()

# Bad input: a missing file gives a non-zero exit and a one-line error.
execute_process(COMMAND "${AHQP}" check "${WORK}/missing.csv" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR err STREQUAL "")
  message(FATAL_ERROR "a missing log was not an error: ${out} ${err}")
endif()
