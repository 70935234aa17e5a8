# Issue 11 items 5 and 6 at the command line: `ahqp run` exits 0 only for a clean run and with a
# documented non-zero code otherwise; stale files of an earlier run are removed and a folder of
# other files is refused; `ahqp check` refuses a broken time column and a header-only log; the
# exit codes are in --help. Inputs: AHQP, SCENARIO (a clean short run), OVERLOAD, WORK.
file(REMOVE_RECURSE "${WORK}")

function(run_ahqp)
  execute_process(COMMAND "${AHQP}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  set(rc "${rc}" PARENT_SCOPE)
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

# Writes the list `lines_var` names to `file`, a line each, with line `index` replaced by `edited`.
function(write_lines_with_row file lines_var index edited)
  set(copy ${${lines_var}})
  list(REMOVE_AT copy ${index})
  list(INSERT copy ${index} "${edited}")
  list(JOIN copy "\n" text)
  file(WRITE "${file}" "${text}\n")
endfunction()

# A clean run exits 0 and leaves a manifest of what it wrote.
run_ahqp(run "${SCENARIO}" --out "${WORK}/clean")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "a clean run exited ${rc}: ${out} ${err}")
endif()
if(NOT EXISTS "${WORK}/clean/.ahqp-outputs" OR NOT EXISTS "${WORK}/clean/snapshot_end.png")
  message(FATAL_ERROR "no manifest or no end snapshot in ${WORK}/clean")
endif()
file(SIZE "${WORK}/clean/snapshot_end.png" png_size)
if(png_size EQUAL 0)
  message(FATAL_ERROR "a 0-byte snapshot passed")
endif()

# A stale snapshot of an earlier run (listed in its manifest) is gone after the next run.
file(WRITE "${WORK}/clean/snapshot_switch_9_free.png" "stale")
file(APPEND "${WORK}/clean/.ahqp-outputs" "snapshot_switch_9_free.png\n")
run_ahqp(run "${SCENARIO}" --out "${WORK}/clean")
if(NOT rc EQUAL 0 OR EXISTS "${WORK}/clean/snapshot_switch_9_free.png")
  message(FATAL_ERROR "the stale snapshot survived the rerun (exit ${rc}): ${err}")
endif()

# A folder holding a file no run wrote is refused (exit 1) and left as it was.
file(WRITE "${WORK}/mine/notes.txt" "my notes\n")
run_ahqp(run "${SCENARIO}" --out "${WORK}/mine")
if(NOT rc EQUAL 1 OR NOT err MATCHES "refused" OR NOT EXISTS "${WORK}/mine/notes.txt"
   OR EXISTS "${WORK}/mine/log.csv")
  message(FATAL_ERROR "a foreign folder was not refused (exit ${rc}): ${err}")
endif()

# An overloaded arm: saturation (5), a safe state (6) or a limit violation (4), never 0, and the
# reason on stderr.
run_ahqp(run "${OVERLOAD}" --out "${WORK}/overload")
if(rc EQUAL 5)
  set(reason "saturated")
elseif(rc EQUAL 6)
  set(reason "safe state")
elseif(rc EQUAL 4)
  set(reason "limit violation")
else()
  message(FATAL_ERROR "the overloaded run exited ${rc} (expected 4, 5 or 6): ${out} ${err}")
endif()
if(NOT err MATCHES "${reason}")
  message(FATAL_ERROR "exit ${rc} without saying '${reason}' on stderr: ${err}")
endif()

# `ahqp check`: the clean log passes; a row with t = 1000, or t = 0, in the middle is an error
# naming its line; a header-only log is refused.
run_ahqp(check "${WORK}/clean/log.csv")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check of the clean log exited ${rc}: ${err}")
endif()
file(STRINGS "${WORK}/clean/log.csv" lines)
list(GET lines 0 header)
foreach(bad 1000 0)
  list(GET lines 501 row)
  string(REGEX REPLACE "^[-+.0-9eE]+" "${bad}" edited "${row}")
  write_lines_with_row("${WORK}/time_${bad}.csv" lines 501 "${edited}")
  run_ahqp(check "${WORK}/time_${bad}.csv")
  if(rc EQUAL 0 OR NOT err MATCHES "line 502 \\(row 501\\): column 't'")
    message(FATAL_ERROR "t = ${bad} in row 501 was not refused (exit ${rc}): ${out} ${err}")
  endif()
endforeach()
# A constant period that is not the run's: the clean log at 2 ms steps (t doubled) is refused,
# beside the run's metrics.json (dt_s) and alone (the 1 ms control period); --dt 0.002 takes it.
list(LENGTH lines count)
math(EXPR last "${count} - 1")
set(slow "${header}")
foreach(i RANGE 1 ${last})
  list(GET lines ${i} row)
  math(EXPR ms "(${i} - 1) * 2")
  math(EXPR sec "${ms} / 1000")
  math(EXPR frac "${ms} % 1000 + 1000")
  string(SUBSTRING "${frac}" 1 3 frac)
  string(REGEX REPLACE "^[-+.0-9eE]+" "${sec}.${frac}" edited "${row}")
  string(APPEND slow "\n${edited}")
endforeach()
file(WRITE "${WORK}/slow/log.csv" "${slow}\n")
file(COPY "${WORK}/clean/metrics.json" DESTINATION "${WORK}/slow")
file(WRITE "${WORK}/slow_alone.csv" "${slow}\n")
foreach(copy "${WORK}/slow/log.csv" "${WORK}/slow_alone.csv")
  run_ahqp(check "${copy}")
  if(rc EQUAL 0 OR NOT err MATCHES "line 3 \\(row 2\\): column 't': expected 0.001")
    message(FATAL_ERROR "a log at 2 ms steps was not refused (${copy}, exit ${rc}): ${out} ${err}")
  endif()
endforeach()
run_ahqp(check "${WORK}/slow_alone.csv" --dt 0.002)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"period_source\": \"--dt\"")
  message(FATAL_ERROR "--dt 0.002 did not take the 2 ms log (exit ${rc}): ${err}")
endif()
# A measured position beyond its range (q_1 = 3.5 rad > 2.8973 in row 801) is reported beside the
# commanded checks, not counted as a violation, and the log is still checked (exit 0).
list(GET lines 801 row)
string(REGEX REPLACE "^([^,]*,[^,]*,)[^,]*" "\\13.5" edited "${row}")
write_lines_with_row("${WORK}/beyond.csv" lines 801 "${edited}")
run_ahqp(check "${WORK}/beyond.csv")
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"measured_position_out_of_range_ticks\": 1"
   OR NOT out MATCHES "\"tick\": 800,[^}]*\"joint_name\": \"joint1\",[^}]*\"quantity\": \"q\",[^}]*\"value\": 3.5")
  message(FATAL_ERROR "q_1 = 3.5 rad in row 801 was not reported (exit ${rc}): ${out} ${err}")
endif()
file(WRITE "${WORK}/header_only.csv" "${header}\n")
run_ahqp(check "${WORK}/header_only.csv")
if(rc EQUAL 0 OR NOT err MATCHES "no data rows")
  message(FATAL_ERROR "a header-only log was not refused (exit ${rc}): ${out} ${err}")
endif()

# Every command lists its exit codes.
foreach(command run demo check)
  run_ahqp(${command} --help)
  if(NOT out MATCHES "Exit status")
    message(FATAL_ERROR "`ahqp ${command} --help` does not list the exit status: ${out}")
  endif()
endforeach()
