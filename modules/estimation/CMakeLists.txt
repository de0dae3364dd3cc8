# visp_estimation: target-motion estimation (linear Kalman filter on the target's relative position, velocity and
# acceleration, with delayed measurements and outlier gating). Eigen stays private.
vispnmpc_add_module(estimation DEPS ${VISP_LIBRARIES} PRIVATE_DEPS Eigen3::Eigen)
