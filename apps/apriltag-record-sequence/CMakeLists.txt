# Records the AprilTag sequences of data/ (tools/record_sequences.sh regenerates them): rendered frames, camera XML,
# states CSV, flown by a controller of the factory.
if(TARGET visp_rendering AND TARGET visp_quadrotor)
  vispnmpc_add_program(tutorial-apriltag-record-sequence tutorial-apriltag-record-sequence.cpp
    LIBS visp_rendering visp_quadrotor vispnmpc_app)
  find_package(OpenCV QUIET COMPONENTS core imgcodecs)
  if(OpenCV_FOUND)
    target_link_libraries(tutorial-apriltag-record-sequence PRIVATE ${OpenCV_LIBS})
    target_include_directories(tutorial-apriltag-record-sequence SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(tutorial-apriltag-record-sequence PRIVATE VISPNMPC_HAVE_OPENCV_IMGCODECS)
  endif()
  if(TARGET visp_flight)
    # --controller nmpc: the NMPC adapter, built by the one controller factory.
    target_link_libraries(tutorial-apriltag-record-sequence PRIVATE visp_flight)
    target_compile_definitions(tutorial-apriltag-record-sequence PRIVATE VISPNMPC_HAVE_FLIGHT)
  endif()
endif()
