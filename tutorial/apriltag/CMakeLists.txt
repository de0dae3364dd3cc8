# AprilTag tutorials: one image to spherical features, recorded-sequence servoing (classical and NMPC), and the tool
# that records the sequences in data/.
if(TARGET visp_rendering)
  vispnmpc_add_program(tutorial-apriltag-sphere-feature tutorial-apriltag-sphere-feature.cpp
    LIBS visp_rendering vispnmpc_app)
endif()
if(TARGET visp_rendering AND TARGET visp_quadrotor)
  vispnmpc_add_program(tutorial-apriltag-record-sequence tutorial-apriltag-record-sequence.cpp
    LIBS visp_rendering visp_quadrotor vispnmpc_app)
  find_package(OpenCV QUIET COMPONENTS core imgcodecs)
  if(OpenCV_FOUND)
    target_link_libraries(tutorial-apriltag-record-sequence PRIVATE ${OpenCV_LIBS})
    target_include_directories(tutorial-apriltag-record-sequence SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(tutorial-apriltag-record-sequence PRIVATE VISPNMPC_HAVE_OPENCV_IMGCODECS)
  endif()
  if(TARGET visp_nmpc)
    target_link_libraries(tutorial-apriltag-record-sequence PRIVATE visp_nmpc)
    target_compile_definitions(tutorial-apriltag-record-sequence PRIVATE VISPNMPC_HAVE_NMPC)
  endif()
endif()
if(TARGET visp_rendering)
  vispnmpc_add_program(tutorial-ibvs-sphere-so3-apriltag-recorded tutorial-ibvs-sphere-so3-apriltag-recorded.cpp
    LIBS visp_rendering vispnmpc_app)
endif()
if(TARGET visp_rendering AND TARGET visp_nmpc)
  vispnmpc_add_program(tutorial-nmpc-apriltag-recorded tutorial-nmpc-apriltag-recorded.cpp
    LIBS visp_rendering visp_nmpc vispnmpc_app)
endif()
