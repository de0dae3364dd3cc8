# Runs the scenario runner briefly and checks metrics.json (doc/simulator.md keys), log.csv and the error paths.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${RUNNER} --scenario stationary --controller ibvs --out ${OUT} --set duration=3 --no-plots
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "runner failed: ${rc}")
endif()
file(READ ${OUT}/metrics.json json)
foreach(key visible_fraction in_bound_fraction max_speed_mps max_roll_deg max_pitch_deg overshoot_m
            final_range_error_m settle_time_s min_range_m nan_commands solve_ms_median solve_ms_p99)
  string(JSON _v ERROR_VARIABLE err GET "${json}" ${key})
  if(err)
    message(FATAL_ERROR "metrics.json lacks ${key}: ${err}")
  endif()
endforeach()
string(JSON scen GET "${json}" scenario)
string(JSON ctrl GET "${json}" controller)
string(JSON dur GET "${json}" parameters duration)
string(JSON nan GET "${json}" nan_commands)
if(NOT scen STREQUAL "stationary" OR NOT ctrl STREQUAL "ibvs" OR NOT dur EQUAL 3 OR NOT nan EQUAL 0)
  message(FATAL_ERROR "unexpected metrics: scenario=${scen} controller=${ctrl} duration=${dur} nan=${nan}")
endif()
file(STRINGS ${OUT}/log.csv lines)
list(LENGTH lines n)
if(NOT n EQUAL 61) # header + 3 s at 20 Hz
  message(FATAL_ERROR "log.csv has ${n} lines, expected 61")
endif()
# The NMPC flies the same scenario through the same runner: no NaN command, metrics keyed the same way.
# Without the wall-time cap (nmpc_time_cap=1000 s): the flight, and so the verdict, does not depend on the machine load.
execute_process(COMMAND ${RUNNER} --scenario stationary --controller nmpc --out ${OUT}/nmpc --set duration=3
                --set nmpc_time_cap=1000 --no-plots RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "runner with --controller nmpc failed: ${rc}")
endif()
file(READ ${OUT}/nmpc/metrics.json json)
string(JSON ctrl GET "${json}" controller)
string(JSON nan GET "${json}" nan_commands)
string(JSON vis GET "${json}" visible_fraction)
# The target 18 m straight ahead stays in the image for the whole approach: measured visible_fraction 1.000 (every
# step); 0.99 allows one step of the 60.
if(NOT ctrl STREQUAL "nmpc" OR NOT nan EQUAL 0 OR vis LESS 0.99)
  message(FATAL_ERROR "unexpected nmpc metrics: controller=${ctrl} nan=${nan} visible_fraction=${vis}")
endif()
# Unknown name, bad value, unknown controller: exit code 2 and a message naming the culprit.
foreach(args "--set;no_such_param=1" "--set;r_star=abc" "--set;dropout=1.5" "--controller;lqr" "--set;nmpc_horizon=0")
  execute_process(COMMAND ${RUNNER} --scenario stationary --out ${OUT}/err ${args} --no-plots
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "expected exit code 2 for ${args}, got ${rc}")
  endif()
  list(GET args 1 what)
  string(REGEX REPLACE "=.*" "" what "${what}")
  string(FIND "${err}" "${what}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "error message for ${args} does not name '${what}': ${err}")
  endif()
endforeach()
