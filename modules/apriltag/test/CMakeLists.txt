# Rendered AprilTag detection: render a tag for known poses, detect it, compare with the true geometry.
if(TARGET visp_apriltag)
  vispnmpc_add_gtest(testAprilTagRendering testAprilTagRendering.cpp LIBS visp_apriltag)
  vispnmpc_add_gtest(testAprilTagSequence testAprilTagSequence.cpp LIBS visp_apriltag)
  vispnmpc_add_gtest(testAprilTagRoi testAprilTagRoi.cpp LIBS visp_apriltag)
  target_compile_definitions(testAprilTagSequence PRIVATE VISPNMPC_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()

# The recorded-sequence tutorials on the committed data (first 40 frames). Measured detection rates over those
# frames: gate 33/40 (at the closest approach the tag is cut by the image border and dropped), fast-pass 27/40
# (the tag leaves the image under 40 deg roll/pitch: true outages). The thresholds (0.7, 0.6) guard against
# detection regressions.
foreach(_prog tutorial-ibvs-sphere-so3-apriltag-recorded tutorial-nmpc-apriltag-recorded)
  if(TARGET ${_prog})
    foreach(_seq gate fast-pass)
      if(_seq STREQUAL "gate")
        set(_rate 0.7)
      else()
        set(_rate 0.6)
      endif()
      add_test(NAME ${_prog}-${_seq}
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${_prog}> -DINPUT=${PROJECT_SOURCE_DIR}/data/${_seq}
          -DOUT=${CMAKE_BINARY_DIR}/test-output/${_prog}-${_seq} -DMAX_FRAMES=40 -DMIN_DETECTION_RATE=${_rate}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/runRecordedTutorial.cmake)
      set_tests_properties(${_prog}-${_seq} PROPERTIES TIMEOUT 120)
    endforeach()
  endif()
endforeach()
if(TARGET tutorial-apriltag-sphere-feature)
  # ViSP's own AprilTag test image: the twelve 36h11 tags 8-19 printed on it, each bearing along its pixel, exit code 0.
  add_test(NAME tutorial-apriltag-sphere-feature-visp-image
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:tutorial-apriltag-sphere-feature> -DMODE=image
      -DIMAGE=/usr/share/visp-images-data/ViSP-images/AprilTag/AprilTag.pgm -DFX=615.1674805 -DFY=615.1675415
      -DU0=312.1889954 -DV0=243.4373779 "-DEXPECTED_IDS=8;9;10;11;12;13;14;15;16;17;18;19"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/checkSphereFeatureTutorial.cmake)
  # Bad option values: exit code 2 (1 for an unknown family, refused at run time) and a message naming the option.
  add_test(NAME tutorial-apriltag-sphere-feature-bad-args
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:tutorial-apriltag-sphere-feature> -DMODE=bad-args
      -DIMAGE=/usr/share/visp-images-data/ViSP-images/AprilTag/AprilTag.pgm
      -P ${CMAKE_CURRENT_SOURCE_DIR}/checkSphereFeatureTutorial.cmake)
endif()

# The live tutorial on a video file made from data/gate during the test (OpenCV VideoWriter, MJPG), compared with
# the PNG tutorial on the same frames.
if(TARGET tutorial-nmpc-apriltag-live AND TARGET tutorial-nmpc-apriltag-recorded)
  find_package(OpenCV REQUIRED COMPONENTS core videoio) # found already for the tutorial
  vispnmpc_add_gtest(testAprilTagLive testAprilTagLive.cpp LIBS visp_apriltag vispnmpc_app opencv_core
    opencv_videoio)
  target_include_directories(testAprilTagLive SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(testAprilTagLive PRIVATE VISPNMPC_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    VISPNMPC_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/apriltag-live"
    VISPNMPC_LIVE_TUTORIAL="$<TARGET_FILE:tutorial-nmpc-apriltag-live>"
    VISPNMPC_PNG_TUTORIAL="$<TARGET_FILE:tutorial-nmpc-apriltag-recorded>")
endif()
