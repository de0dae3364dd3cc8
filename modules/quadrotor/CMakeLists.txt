# visp_quadrotor: quadrotor + camera truth simulator, targets, scenario runner core, classical IBVS baseline.
vispnmpc_add_module(quadrotor DEPS ${VISP_LIBRARIES} PRIVATE_DEPS Eigen3::Eigen)
