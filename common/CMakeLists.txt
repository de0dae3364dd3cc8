# Helpers shared by the programs of example/ and tutorial/ (not installed): running a helper program without a shell
# and the output-folder policy (refuse foreign folders, atomic files, interrupted-run marker).
add_library(vispnmpc_app STATIC src/vpProgramSpawn.cpp src/vpOutputFolder.cpp src/vpProgramArgs.cpp)
target_include_directories(vispnmpc_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(vispnmpc_app SYSTEM PUBLIC ${VISP_INCLUDE_DIRS})
target_link_libraries(vispnmpc_app PUBLIC ${VISP_LIBRARIES})
target_compile_options(vispnmpc_app PRIVATE -Wall -Wextra)
