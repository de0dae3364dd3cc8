# Runs servoSimuSphereSO3FourPointsNMPCCamVelocity and checks its metrics.json: the NMPC converged with every point
# inside the image bound at every step and no twist component beyond its limit, and it retreated less than the
# classical image-point controller.
# Usage: cmake -DEXE=<program> -DOUT=<dir> -P checkExampleNMPCMetrics.cmake
include(${CMAKE_CURRENT_LIST_DIR}/../../../cmake/vpCheckScript.cmake)
vp_check_example_metrics(1000 json trajectory.csv)
string(JSON in_bound GET "${json}" nmpc in_bound_fraction)
string(JSON vmax GET "${json}" nmpc max_translation_mps)
string(JSON wmax GET "${json}" nmpc max_rotation_radps)
string(JSON vlim GET "${json}" scenario vmax_mps)
string(JSON wlim GET "${json}" scenario wmax_radps)
if(NOT in_bound EQUAL 1)
  message(FATAL_ERROR "NMPC left the image bound (in-bound fraction ${in_bound})")
endif()
if(vmax GREATER vlim OR wmax GREATER wlim)
  message(FATAL_ERROR "NMPC twist beyond its limits: ${vmax} > ${vlim} or ${wmax} > ${wlim}")
endif()
vp_check_converged_retreat("${json}" nmpc)
