# AprilTag tutorials: one image to spherical features, recorded-sequence servoing (classical and NMPC), live images.
# The recorder of the sequences in data/ is in apps/apriltag-record-sequence/.
if(TARGET visp_apriltag)
  vispnmpc_add_program(tutorial-apriltag-sphere-feature tutorial-apriltag-sphere-feature.cpp
    LIBS visp_apriltag vispnmpc_app)
endif()
if(TARGET visp_apriltag)
  vispnmpc_add_program(tutorial-ibvs-sphere-so3-apriltag-recorded tutorial-ibvs-sphere-so3-apriltag-recorded.cpp
    LIBS visp_apriltag vispnmpc_apriltag_app)
endif()
if(TARGET visp_apriltag AND TARGET visp_nmpc)
  vispnmpc_add_program(tutorial-nmpc-apriltag-recorded tutorial-nmpc-apriltag-recorded.cpp
    LIBS visp_apriltag visp_nmpc vispnmpc_apriltag_app)
endif()
# Live camera or video file (OpenCV videoio): detect, estimate, solve every frame, with per-frame timings.
if(TARGET visp_apriltag AND TARGET visp_nmpc AND TARGET visp_estimation)
  find_package(OpenCV QUIET COMPONENTS core imgproc videoio)
  if(OpenCV_FOUND)
    vispnmpc_add_program(tutorial-nmpc-apriltag-live tutorial-nmpc-apriltag-live.cpp
      LIBS visp_apriltag visp_nmpc visp_estimation vispnmpc_apriltag_app opencv_core opencv_imgproc opencv_videoio)
    target_include_directories(tutorial-nmpc-apriltag-live SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  else()
    message(STATUS "tutorial-nmpc-apriltag-live: OpenCV videoio not found (Debian: libopencv-videoio-dev), skipped")
  endif()
endif()
