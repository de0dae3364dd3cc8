# Module nmpc: vpServoNMPC, the model predictive spherical IBVS task solved with Ceres (doc/design.md, doc/nmpc.md),
# and vpServoNMPCTracking, the task with the target-motion estimator of module estimation.
# Eigen and Ceres stay private: the public headers only use ViSP types.
vispnmpc_add_module(nmpc DEPS visp_sphere visp_estimation ${VISP_LIBRARIES} PRIVATE_DEPS Ceres::ceres Eigen3::Eigen)
