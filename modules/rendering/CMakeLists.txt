# Module rendering: image-in-the-loop AprilTag target (tag texture, camera-view rendering, detection into
# vpFeatureSphereSO3, and the render+detect measurement used by the scenario runner).
# apriltag is linked explicitly: ViSP's detector does not export it, and the texture comes from apriltag_to_image().
vispnmpc_add_module(rendering DEPS visp_sphere ${VISP_LIBRARIES} PRIVATE_DEPS apriltag::apriltag Eigen3::Eigen)
# sequence.json is parsed with nlohmann-json (header-only, used in the sources only: not a dependency of users).
target_include_directories(visp_rendering SYSTEM PRIVATE
  $<TARGET_PROPERTY:nlohmann_json::nlohmann_json,INTERFACE_INCLUDE_DIRECTORIES>)
