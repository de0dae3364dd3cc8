# Monte-Carlo robustness evaluation: nmpc-montecarlo --runs K --seed S --controller nmpc|ibvs --out DIR.
# Its ctest lives in test/robustness/.
if(TARGET visp_flight)
  vispnmpc_add_program(nmpc-montecarlo nmpc-montecarlo.cpp mcFlight.cpp
    LIBS visp_flight vispnmpc_app vispnmpc_flight_app Threads::Threads)
  target_compile_definitions(nmpc-montecarlo PRIVATE VISPNMPC_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
endif()
