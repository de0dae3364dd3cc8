# ViSP extension: model-predictive spherical IBVS on SO(3) for quadrotors.
# A plain CMake project that imitates ViSP's module layout (Debian's ViSP 3.5 ships no module macros).
cmake_minimum_required(VERSION 3.16)
project(VISPNMPC VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(VISPNMPC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VISPNMPC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VISPNMPC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(VISPNMPC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(VISP 3.5 REQUIRED COMPONENTS core vision visual_features vs robot io gui detection)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.0 REQUIRED)
find_package(apriltag REQUIRED)
find_package(Threads REQUIRED)
# Programs only (command lines and JSON files of example/, tutorial/, common/): header-only, not exported.
find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# <visp3/vispnmpc_config.h>: the project's version and its export macro VISPNMPC_EXPORT, included by every public
# header of the modules (the counterpart of ViSP's generated vpConfig.h).
configure_file(cmake/vispnmpc_config.h.in ${PROJECT_BINARY_DIR}/include/visp3/vispnmpc_config.h @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/visp3/vispnmpc_config.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/visp3)

# vispnmpc_add_module(<name> DEPS <targets...>): library visp_<name> from modules/<name>/src, headers in
# modules/<name>/include/visp3/<name>/ (and the generated <visp3/vispnmpc_config.h>), exported as
# VISPNMPC::visp_<name>.
function(vispnmpc_add_module name)
  cmake_parse_arguments(M "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(visp_${name} ${_src})
  add_library(VISPNMPC::visp_${name} ALIAS visp_${name})
  target_include_directories(visp_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Debian's exported ViSP targets omit the multiarch include path; add it explicitly.
  target_include_directories(visp_${name} SYSTEM PUBLIC ${VISP_INCLUDE_DIRS})
  target_link_libraries(visp_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  target_compile_options(visp_${name} PRIVATE -Wall -Wextra)
  set_target_properties(visp_${name} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  install(TARGETS visp_${name} EXPORT VISPNMPCTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY VISPNMPC_MODULES visp_${name})
endfunction()

# vispnmpc_add_program(<name> <sources...> LIBS <targets...>): an executable in build/bin.
function(vispnmpc_add_program name)
  cmake_parse_arguments(P "" "" "LIBS" ${ARGN})
  add_executable(${name} ${P_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${P_LIBS})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

# vispnmpc_add_subdirectories(): add_subdirectory() of every sub-folder of the current source folder that has a
# CMakeLists.txt, in name order (example/, tutorial/, apps/, test/: one folder per topic or program).
function(vispnmpc_add_subdirectories)
  file(GLOB _dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _dirs)
  foreach(_d ${_dirs})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_d} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/CMakeLists.txt)
      add_subdirectory(${_d})
    endif()
  endforeach()
endfunction()

add_subdirectory(modules)

# One target a downstream project links: VISPNMPC::visp_nmpc_all (every module of this project).
get_property(_modules GLOBAL PROPERTY VISPNMPC_MODULES)
add_library(visp_nmpc_all INTERFACE)
add_library(VISPNMPC::visp_nmpc_all ALIAS visp_nmpc_all)
target_link_libraries(visp_nmpc_all INTERFACE ${_modules})
install(TARGETS visp_nmpc_all EXPORT VISPNMPCTargets)
install(EXPORT VISPNMPCTargets NAMESPACE VISPNMPC:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/VISPNMPC)
configure_package_config_file(cmake/VISPNMPCConfig.cmake.in ${CMAKE_BINARY_DIR}/VISPNMPCConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/VISPNMPC)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/VISPNMPCConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/VISPNMPCConfig.cmake ${CMAKE_BINARY_DIR}/VISPNMPCConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/VISPNMPC)

# Helpers shared by the programs (output folders, running the plotting scripts, copied next to bin/).
add_subdirectory(common)
add_subdirectory(example)
add_subdirectory(tutorial)
add_subdirectory(apps)
# The Python module vispnmpc (when Python 3 and pybind11 are found). Not in a sanitizer build: an instrumented
# extension module needs the sanitizer runtime preloaded into the interpreter.
if(NOT VISPNMPC_SANITIZE)
  add_subdirectory(python)
endif()
if(VISPNMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
