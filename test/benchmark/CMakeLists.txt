# Google Benchmark programs (single thread).
if(VISPNMPC_BUILD_BENCHMARKS)
  vispnmpc_add_program(bench-nmpc benchNMPC.cpp LIBS visp_nmpc benchmark::benchmark)
  target_include_directories(bench-nmpc PRIVATE ${CMAKE_SOURCE_DIR}/test/nmpc)
  # vpServoNMPCCamera (velocity-controlled camera) in the closed-loop flights of the hard initial poses.
  vispnmpc_add_program(bench-nmpc-camera benchNMPCCamera.cpp LIBS visp_nmpc benchmark::benchmark)
  target_include_directories(bench-nmpc-camera PRIVATE ${CMAKE_SOURCE_DIR}/test/nmpc)
  if(TARGET visp_rendering AND TARGET visp_flight)
    vispnmpc_add_program(bench-apriltag benchAprilTag.cpp LIBS visp_rendering visp_flight visp_quadrotor
      benchmark::benchmark)
  endif()
endif()
