# Module sphere: the S^2-on-SO(3) bearing element, the vpFeatureSphereSO3 visual feature and its builders.
vispnmpc_add_module(sphere DEPS ${VISP_LIBRARIES} PRIVATE_DEPS Eigen3::Eigen)
