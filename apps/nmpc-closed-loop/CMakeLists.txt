# Development tool: vpServoNMPC on the model-only test plant of the nmpc tests (modules/nmpc/test/nmpcClosedLoop.h),
# with per-step solver statistics, for tuning.
vispnmpc_add_program(nmpc-closed-loop nmpcClosedLoopTool.cpp LIBS visp_nmpc vispnmpc_app)
target_include_directories(nmpc-closed-loop PRIVATE ${PROJECT_SOURCE_DIR}/modules/nmpc/test)
