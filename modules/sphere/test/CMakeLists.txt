# Tests of the sphere module (vpSphereSO3, vpFeatureSphereSO3, vpFeatureBuilderSphereSO3).
vispnmpc_add_gtest(testSphereSO3 testSphereSO3.cpp LIBS visp_sphere)
vispnmpc_add_gtest(testFeatureSphereSO3 testFeatureSphereSO3.cpp LIBS visp_sphere)

# The example with a short budget: metrics.json exists and the sphere feature converged.
add_test(NAME servoSimuSphereSO3FourPointsCamVelocity-metrics
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:servoSimuSphereSO3FourPointsCamVelocity>
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example-out -P ${CMAKE_CURRENT_SOURCE_DIR}/checkExampleMetrics.cmake)
set_tests_properties(servoSimuSphereSO3FourPointsCamVelocity-metrics PROPERTIES TIMEOUT 120)
# The NMPC example (vpServoNMPCCamera vs the two classical controllers from the same pose).
if(TARGET servoSimuSphereSO3FourPointsNMPCCamVelocity)
  add_test(NAME servoSimuSphereSO3FourPointsNMPCCamVelocity-metrics
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:servoSimuSphereSO3FourPointsNMPCCamVelocity>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example-nmpc-out -P ${CMAKE_CURRENT_SOURCE_DIR}/checkExampleNMPCMetrics.cmake)
  set_tests_properties(servoSimuSphereSO3FourPointsNMPCCamVelocity-metrics PROPERTIES TIMEOUT 120)
endif()

# Builders; the AprilTag test renders tags with the apriltag library (ViSP's detector does not export it);
vispnmpc_add_gtest(testFeatureBuilderSphereSO3 testFeatureBuilderSphereSO3.cpp LIBS visp_sphere apriltag::apriltag
  apriltag::apriltag-utils) # image_u8_destroy lives in apriltag-utils
