# Modules in dependency order; each folder is one ViSP-like module (include/visp3/<name>, src/).
foreach(_m sphere estimation quadrotor apriltag nmpc flight)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_m}/CMakeLists.txt)
    add_subdirectory(${_m})
  endif()
endforeach()
