# Scenario runner: flies a scenario of doc/simulator.md with a controller, writes metrics.json, log.csv and figures.
if(TARGET visp_flight AND TARGET visp_rendering)
  vispnmpc_add_program(tutorial-nmpc-quadrotor tutorial-nmpc-quadrotor.cpp
    LIBS visp_flight visp_rendering vispnmpc_app vispnmpc_flight_app)
  target_compile_definitions(tutorial-nmpc-quadrotor PRIVATE VISPNMPC_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
endif()
