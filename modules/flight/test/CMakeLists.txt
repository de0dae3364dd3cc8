# The controllers behind the simulator's controller interface (module visp_flight).
if(TARGET visp_flight)
  # The NMPC adapter: latency, the reversing gate, bad input, outages, the actuation lag.
  vispnmpc_add_gtest(testQuadrotorNMPCController testQuadrotorNMPCController.cpp LIBS visp_flight)
  vispnmpc_add_gtest(testQuadrotorControllerFactory testQuadrotorControllerFactory.cpp LIBS visp_flight)
  # The baselines ibvs-est and follow: flights, option checks, actuation limits.
  vispnmpc_add_gtest(testQuadrotorBaselines testQuadrotorBaselines.cpp LIBS visp_flight)
  # vpServoNMPCTracking composed by hand with the library defaults flies the gate as the scenario runner does.
  vispnmpc_add_gtest(testServoNMPCTrackingGate testServoNMPCTrackingGate.cpp LIBS visp_flight)
  target_link_libraries(testServoNMPCTrackingGate PRIVATE nlohmann_json::nlohmann_json)
endif()
if(TARGET vispnmpc_flight_app)
  vispnmpc_add_gtest(testFlightParameters testFlightParameters.cpp LIBS vispnmpc_flight_app)
endif()
# The tracking tutorial (doc/tutorial-nmpc-tracking.md) against the scenario runner on the gate.
if(TARGET tutorial-nmpc-tracking AND TARGET tutorial-nmpc-quadrotor)
  add_test(NAME tutorial-nmpc-tracking
    COMMAND ${CMAKE_COMMAND} -DTUTORIAL=$<TARGET_FILE:tutorial-nmpc-tracking>
            -DRUNNER=$<TARGET_FILE:tutorial-nmpc-quadrotor> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tracking-out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/checkTutorialTracking.cmake)
  set_tests_properties(tutorial-nmpc-tracking PROPERTIES TIMEOUT 180)
endif()
