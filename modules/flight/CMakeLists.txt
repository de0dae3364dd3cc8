# Glue between the task classes and the simulator: controllers behind vpQuadrotorController.
if(TARGET visp_quadrotor AND TARGET visp_nmpc AND TARGET visp_estimation)
  vispnmpc_add_module(flight DEPS visp_nmpc visp_quadrotor visp_estimation ${VISP_LIBRARIES})
endif()
