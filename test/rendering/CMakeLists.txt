# Rendered AprilTag detection: render a tag for known poses, detect it, compare with the true geometry.
if(TARGET visp_rendering)
  vispnmpc_add_gtest(test_rendering testAprilTagRendering.cpp LIBS visp_rendering)
endif()
