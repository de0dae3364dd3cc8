# Robustness: failure behaviour of the feature and the NMPC task, and a short Monte-Carlo smoke run.
if(TARGET visp_nmpc AND TARGET visp_sphere)
  vispnmpc_add_gtest(testRobustness testNMPCOutage.cpp testNMPCSolverTrouble.cpp testBadInputWalk.cpp
    LIBS visp_nmpc visp_sphere ${VISP_LIBRARIES})
endif()
# The single output files of the programs (benchmark reports, per-frame tables, fuzzing findings) and exact inputs.
vispnmpc_add_gtest(testOutputFiles testNewFile.cpp LIBS vispnmpc_app)

if(TARGET nmpc-montecarlo)
  # 4 short runs per controller, twice (1 and 2 threads): no crash, no NaN, identical runs.csv up to timing columns.
  foreach(_c ibvs nmpc ibvs-est follow)
    add_test(NAME nmpc-montecarlo-${_c}-smoke
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:nmpc-montecarlo> -DCONTROLLER=${_c}
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/montecarlo_${_c} -P ${CMAKE_CURRENT_SOURCE_DIR}/checkMonteCarlo.cmake)
    set_tests_properties(nmpc-montecarlo-${_c}-smoke PROPERTIES TIMEOUT 300)
  endforeach()
  # The envelope sweep: one run per cell, each on its cell, the figures written.
  add_test(NAME nmpc-montecarlo-envelope
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:nmpc-montecarlo> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/montecarlo_envelope
            -P ${CMAKE_CURRENT_SOURCE_DIR}/checkMonteCarloEnvelope.cmake)
  set_tests_properties(nmpc-montecarlo-envelope PROPERTIES TIMEOUT 120)
  # 4 shards of a 6-run campaign merged equal the unsharded campaign (timings aside); bad merges are refused.
  add_test(NAME nmpc-montecarlo-shards
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:nmpc-montecarlo> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/montecarlo_shards
            -P ${CMAKE_CURRENT_SOURCE_DIR}/checkMonteCarloShards.cmake)
  set_tests_properties(nmpc-montecarlo-shards PROPERTIES TIMEOUT 300)
endif()

# Command-line behaviour on bad inputs (cli_checks.sh): one case per defect class.
if(TARGET tutorial-nmpc-quadrotor AND TARGET nmpc-montecarlo AND TARGET tutorial-nmpc-apriltag-recorded)
  set(VISPNMPC_CLI_CASES shell-injection frame-pairing crashes silent-garbage hang atomic-outputs small uniform)
  foreach(_case ${VISPNMPC_CLI_CASES})
    add_test(NAME cli-${_case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_checks.sh ${_case} ${CMAKE_BINARY_DIR}/bin
              ${CMAKE_CURRENT_BINARY_DIR}/cli ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli-${_case} PROPERTIES TIMEOUT 600) # generous: sanitizer builds run the programs 5-10x slower
  endforeach()
endif()

# The output-folder policy and the input-file checks of every program (output_policy.sh): one case per class.
if(TARGET tutorial-nmpc-quadrotor AND TARGET nmpc-montecarlo AND TARGET tutorial-nmpc-apriltag-recorded)
  foreach(_case folders concurrent inputs shards write-error scripts programs)
    add_test(NAME output-policy-${_case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/output_policy.sh ${_case} ${CMAKE_BINARY_DIR}/bin
              ${CMAKE_CURRENT_BINARY_DIR}/policy ${PROJECT_SOURCE_DIR})
    set_tests_properties(output-policy-${_case} PROPERTIES TIMEOUT 900)
  endforeach()
endif()
