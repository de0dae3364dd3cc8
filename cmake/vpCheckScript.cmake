# Steps shared by the test scripts run with cmake -P.

# vp_check_run(<what> <out_var> <command> [args...]): runs the command, fails naming <what> with its exit code and
# standard error when it does not exit 0, and stores its standard output in <out_var>.
function(vp_check_run what out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}): ${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# vp_check_finite(<text>): fails when <text> holds a printed nan or inf.
function(vp_check_finite text)
  if(text MATCHES "nan|inf")
    message(FATAL_ERROR "non-finite value printed")
  endif()
endfunction()

# vp_check_example_metrics(<max_iter> <json_var> [outputs...]): runs ${EXE} --out ${OUT} --max-iter <max_iter> in an
# emptied ${OUT}, fails unless it wrote metrics.json and each of <outputs>, and stores metrics.json in <json_var>.
function(vp_check_example_metrics max_iter json_var)
  file(REMOVE_RECURSE ${OUT})
  vp_check_run("example" out ${EXE} --out ${OUT} --max-iter ${max_iter})
  foreach(f metrics.json ${ARGN})
    if(NOT EXISTS ${OUT}/${f})
      message(FATAL_ERROR "example output ${f} missing in ${OUT}")
    endif()
  endforeach()
  file(READ ${OUT}/metrics.json json)
  set(${json_var} "${json}" PARENT_SCOPE)
endfunction()

# vp_check_converged_retreat(<json> <controller>): fails unless the run <controller> of metrics.json <json> converged
# and retreated less (max_retreat_m) than the classical image-point run "point"; prints both retreats.
function(vp_check_converged_retreat json controller)
  string(JSON converged GET "${json}" ${controller} converged)
  string(JSON retreat GET "${json}" ${controller} max_retreat_m)
  string(JSON point_retreat GET "${json}" point max_retreat_m)
  if(NOT converged)
    message(FATAL_ERROR "${controller} run did not converge: ${json}")
  endif()
  if(NOT retreat LESS point_retreat)
    message(FATAL_ERROR "${controller} retreat ${retreat} m not below point retreat ${point_retreat} m")
  endif()
  message(STATUS "${controller} converged; retreat ${controller} ${retreat} m, point ${point_retreat} m")
endfunction()
