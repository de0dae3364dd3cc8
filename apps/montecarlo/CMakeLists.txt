# Monte-Carlo robustness evaluation: nmpc-montecarlo --runs K --seed S --controller nmpc|ibvs --out DIR.
# Its ctests live in test/robustness/; its figures come from tools/plot_montecarlo.py (vpProgramScriptPath()).
if(TARGET visp_flight)
  vispnmpc_add_program(nmpc-montecarlo nmpc-montecarlo.cpp mcCampaign.cpp mcFlight.cpp mcMerge.cpp mcReport.cpp
    LIBS visp_flight vispnmpc_app vispnmpc_flight_app Threads::Threads)
endif()
