# Development tool: vpServoNMPC on the model-only plant (nmpcClosedLoop.h, nmpcTestPlant.h: also the closed loop of
# the nmpc tests and the benchmark), with per-step solver statistics, for tuning.
vispnmpc_add_program(nmpc-closed-loop nmpcClosedLoopTool.cpp LIBS visp_nmpc vispnmpc_app)
