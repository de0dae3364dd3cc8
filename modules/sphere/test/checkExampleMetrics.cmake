# Runs the classical IBVS example with a short iteration budget and checks its metrics.json:
# the sphere run converged, and it retreated less than the image-point run (the reason for the feature).
# Usage: cmake -DEXE=<program> -DOUT=<dir> -P checkExampleMetrics.cmake
include(${CMAKE_CURRENT_LIST_DIR}/../../../cmake/vpCheckScript.cmake)
vp_check_example_metrics(800 json trajectory.csv image_trajectories_visp.png)
vp_check_converged_retreat("${json}" sphere)
