# Scenario runner: flies a scenario of doc/simulator.md with a controller, writes metrics.json, log.csv and figures.
if(TARGET visp_flight AND TARGET visp_rendering)
  vispnmpc_add_program(tutorial-nmpc-quadrotor tutorial-nmpc-quadrotor.cpp
    LIBS visp_flight visp_rendering vispnmpc_app)
  target_compile_definitions(tutorial-nmpc-quadrotor PRIVATE VISPNMPC_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
endif()
# The tutorial of doc/tutorial-nmpc.md: one stationary-target flight, range and command printed per step.
if(TARGET visp_nmpc AND TARGET visp_quadrotor)
  vispnmpc_add_program(tutorial-nmpc-sphere-so3 tutorial-nmpc-sphere-so3.cpp LIBS visp_nmpc visp_quadrotor)
endif()
