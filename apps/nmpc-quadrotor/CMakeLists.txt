# Scenario runner: flies a scenario of doc/simulator.md with a controller, writes metrics.json, log.csv and figures
# (tools/plot_flight.py, found through vpProgramScriptPath()). Its ctests: modules/quadrotor/test/, test/robustness/.
if(TARGET visp_flight AND TARGET visp_apriltag)
  vispnmpc_add_program(tutorial-nmpc-quadrotor tutorial-nmpc-quadrotor.cpp
    LIBS visp_flight visp_apriltag vispnmpc_app vispnmpc_flight_app)
endif()
