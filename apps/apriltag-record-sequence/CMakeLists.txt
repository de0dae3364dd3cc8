# Records the AprilTag sequences of data/ (tools/record_sequences.sh regenerates them): rendered frames, camera XML,
# states CSV, flown by a controller of the factory in the scenario's closed loop (--set, vpQuadrotorControllerFactory).
if(TARGET visp_apriltag AND TARGET visp_flight)
  vispnmpc_add_program(tutorial-apriltag-record-sequence tutorial-apriltag-record-sequence.cpp
    LIBS visp_apriltag visp_flight vispnmpc_app vispnmpc_flight_app)
  find_package(OpenCV QUIET COMPONENTS core imgcodecs)
  if(OpenCV_FOUND)
    target_link_libraries(tutorial-apriltag-record-sequence PRIVATE ${OpenCV_LIBS})
    target_include_directories(tutorial-apriltag-record-sequence SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(tutorial-apriltag-record-sequence PRIVATE VISPNMPC_HAVE_OPENCV_IMGCODECS)
  endif()
endif()
