# The Python module vispnmpc (pybind11, numpy at the boundary), built when Python 3 and pybind11 are found
# (Debian: python3-dev, pybind11-dev). From the build tree: PYTHONPATH=<build>/python. Installed by cmake --install
# into <prefix>/${VISPNMPC_PYTHON_INSTALL_DIR}. Tests (pytest, python3-pytest) in tests/, registered with ctest.
if(NOT TARGET visp_flight OR NOT TARGET visp_apriltag OR NOT TARGET vispnmpc_flight_app)
  return()
endif()
# Debian's interpreter, the one that sees Debian's numpy (an interpreter earlier in PATH may not).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the vispnmpc module")
endif()
find_package(Python3 COMPONENTS Interpreter Development)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module vispnmpc: Python 3 development files or pybind11 not found, skipped "
                 "(Debian: python3-dev pybind11-dev)")
  return()
endif()

file(GLOB _vispnmpc_py_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(vispnmpc ${_vispnmpc_py_src})
target_link_libraries(vispnmpc PRIVATE visp_nmpc visp_estimation visp_apriltag visp_flight visp_quadrotor
  vispnmpc_flight_app vispnmpc_app)
target_compile_options(vispnmpc PRIVATE -Wall -Wextra)
set_target_properties(vispnmpc PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)

set(VISPNMPC_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Install folder of the Python module, relative to the prefix")
# The module finds the project's libraries in <prefix>/${CMAKE_INSTALL_LIBDIR} relative to itself.
file(RELATIVE_PATH _vispnmpc_py_rpath /${VISPNMPC_PYTHON_INSTALL_DIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(vispnmpc PROPERTIES INSTALL_RPATH "$ORIGIN/${_vispnmpc_py_rpath}")
install(TARGETS vispnmpc LIBRARY DESTINATION ${VISPNMPC_PYTHON_INSTALL_DIR})
# Its tests and the lessons of tutorial/python/ are registered in test/python/.
