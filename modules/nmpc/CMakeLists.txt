# Module nmpc: vpServoNMPC, the model predictive spherical IBVS task solved with Ceres (doc/nmpc.md, 5).
# Eigen and Ceres stay private: the public headers only use ViSP types.
vispnmpc_add_module(nmpc DEPS visp_sphere ${VISP_LIBRARIES} PRIVATE_DEPS Ceres::ceres Eigen3::Eigen)
