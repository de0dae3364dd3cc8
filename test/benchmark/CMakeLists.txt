# Google Benchmark programs (single thread).
if(VISPNMPC_BUILD_BENCHMARKS)
  # The main() of every benchmark program: Google Benchmark's run, the report file written new (benchMain.h).
  add_library(vispnmpc_bench_main STATIC benchMain.cpp)
  target_link_libraries(vispnmpc_bench_main PUBLIC vispnmpc_app benchmark::benchmark)
  target_compile_options(vispnmpc_bench_main PRIVATE -Wall -Wextra)
  vispnmpc_add_program(bench-nmpc benchNMPC.cpp LIBS visp_nmpc vispnmpc_bench_main)
  target_include_directories(bench-nmpc PRIVATE ${CMAKE_SOURCE_DIR}/apps/nmpc-closed-loop)
  # vpServoNMPCCamera (velocity-controlled camera) in the closed-loop flights of the hard initial poses.
  vispnmpc_add_program(bench-nmpc-camera benchNMPCCamera.cpp LIBS visp_nmpc vispnmpc_app vispnmpc_bench_main)
  target_include_directories(bench-nmpc-camera PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/test)
  # Speed of the simulator (not a test): a 20 s flight of each scenario with the IBVS baseline.
  if(TARGET visp_quadrotor)
    vispnmpc_add_program(bench-quadrotor-simulator benchQuadrotorSimulator.cpp LIBS visp_quadrotor vispnmpc_bench_main)
  endif()
  # One control step of the target-motion estimator, with and without the frequency fit; one fit.
  if(TARGET visp_estimation)
    vispnmpc_add_program(bench-target-estimator benchTargetEstimator.cpp LIBS visp_estimation Eigen3::Eigen
      vispnmpc_bench_main)
    target_include_directories(bench-target-estimator PRIVATE ${CMAKE_SOURCE_DIR}/modules/estimation/src)
  endif()
  if(TARGET visp_apriltag AND TARGET visp_flight)
    vispnmpc_add_program(bench-apriltag benchAprilTag.cpp LIBS visp_apriltag visp_flight visp_quadrotor
      vispnmpc_bench_main)
  endif()
endif()
