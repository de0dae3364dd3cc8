# visp_quadrotor: quadrotor + camera truth simulator, targets, scenario runner core, classical IBVS baseline.
vispnmpc_add_module(quadrotor DEPS ${VISP_LIBRARIES} PRIVATE_DEPS Eigen3::Eigen)
# metrics JSON is written with nlohmann-json (header-only, used in the sources only: not a dependency of users).
target_include_directories(visp_quadrotor SYSTEM PRIVATE
  $<TARGET_PROPERTY:nlohmann_json::nlohmann_json,INTERFACE_INCLUDE_DIRECTORIES>)
