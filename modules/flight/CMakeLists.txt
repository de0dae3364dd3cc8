# Glue between the task classes and the simulator: controllers behind vpQuadrotorController, and the image-in-the-loop
# measurement source of the scenarios (an AprilTag rendered and detected each step).
if(TARGET visp_quadrotor AND TARGET visp_nmpc AND TARGET visp_estimation AND TARGET visp_apriltag)
  vispnmpc_add_module(flight DEPS visp_nmpc visp_quadrotor visp_estimation visp_apriltag ${VISP_LIBRARIES})
endif()
