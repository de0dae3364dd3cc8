# Module apriltag: everything about the AprilTag target of image-in-the-loop runs: its texture, its rendering in the
# camera view, its detection into vpFeatureSphereSO3 (region of interest, adaptive decimation), the render+detect
# measurement used by the scenario runner, and recorded sequences of it (sequence.json, PNG frames).
# apriltag is linked explicitly: ViSP's detector does not export it, and the texture comes from apriltag_to_image().
vispnmpc_add_module(apriltag DEPS visp_sphere ${VISP_LIBRARIES} PRIVATE_DEPS apriltag::apriltag Eigen3::Eigen)
# sequence.json is parsed with nlohmann-json (header-only, used in the sources only: not a dependency of users).
target_include_directories(visp_apriltag SYSTEM PRIVATE
  $<TARGET_PROPERTY:nlohmann_json::nlohmann_json,INTERFACE_INCLUDE_DIRECTORIES>)
# Input files are read with the programs' checks (regular file, bounded size, strict numbers: vpInputFile.h, header
# only, not installed).
target_include_directories(visp_apriltag PRIVATE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/common/include>)
