# Helpers shared by the programs of example/, tutorial/ and apps/ (not installed): running a helper program without a
# shell, the output-folder policy (run record, lock, files created new and renamed into place, interrupted-run
# marker), checked input files and strict numbers (vpInputFile.h), the command line (CLI11) and JSON (nlohmann-json).
add_library(vispnmpc_app STATIC src/vpProgramSpawn.cpp src/vpOutputFolder.cpp src/vpOutputFile.cpp src/vpNewFile.cpp src/vpProgramArgs.cpp
  src/vpProgramCli.cpp src/vpProgramJson.cpp src/vpRunStatistics.cpp)
target_include_directories(vispnmpc_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(vispnmpc_app SYSTEM PUBLIC ${VISP_INCLUDE_DIRS})
target_link_libraries(vispnmpc_app PUBLIC ${VISP_LIBRARIES} CLI11::CLI11 nlohmann_json::nlohmann_json)
# PNG outputs are encoded in memory (OpenCV) and written by the output folder, every write checked.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
target_include_directories(vispnmpc_app SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vispnmpc_app PRIVATE opencv_core opencv_imgcodecs)
target_compile_options(vispnmpc_app PRIVATE -Wall -Wextra)
# What the AprilTag tutorials share: the recorded-sequence command line, frames read by index and detected, the
# annotated frames and their window, and the run summary.
if(TARGET visp_apriltag)
  add_library(vispnmpc_apriltag_app STATIC src/vpRecordedSequenceCli.cpp src/vpRecordedFrames.cpp src/vpFrameViewer.cpp
    src/vpAnnotatedFrames.cpp src/vpRecordedRunSummary.cpp)
  target_link_libraries(vispnmpc_apriltag_app PUBLIC visp_apriltag vispnmpc_app)
  target_compile_options(vispnmpc_apriltag_app PRIVATE -Wall -Wextra)
endif()
# The flight programs' name=value parameters (--set): one table mapping each name onto a field of the typed options
# of visp_quadrotor and visp_flight; and the scenario runner's metrics.json.
if(TARGET visp_flight)
  add_library(vispnmpc_flight_app STATIC src/vpFlightParameters.cpp src/vpFlightMetricsJson.cpp)
  target_include_directories(vispnmpc_flight_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(vispnmpc_flight_app PUBLIC visp_flight visp_quadrotor vispnmpc_app)
  target_compile_options(vispnmpc_flight_app PRIVATE -Wall -Wextra)
endif()

# The plotting scripts the programs run, copied to <build>/share/vispnmpc/tools/ where vpProgramScriptPath() finds
# them relative to bin/ (re-copied whenever a script changes): no source path is compiled into a program.
file(GLOB _vispnmpc_scripts CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*.py)
foreach(_s ${_vispnmpc_scripts})
  get_filename_component(_name ${_s} NAME)
  configure_file(${_s} ${CMAKE_BINARY_DIR}/share/vispnmpc/tools/${_name} COPYONLY)
endforeach()
