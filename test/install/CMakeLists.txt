# Installs this build into a temporary prefix, then configures, builds and runs a tiny downstream ViSP project that
# does find_package(VISPNMPC) and links VISPNMPC::visp_nmpc_all. Needs the whole project built first.
add_test(NAME install-downstream
  COMMAND ${CMAKE_COMMAND}
          -DBUILD_DIR=${CMAKE_BINARY_DIR}
          -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
          -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/downstream
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/downstream-build
          -DCONFIG=$<CONFIG>
          "-DLINK_FLAGS=$<$<BOOL:${VISPNMPC_SANITIZE}>:-fsanitize=address,undefined>"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/runDownstream.cmake)
set_tests_properties(install-downstream PROPERTIES TIMEOUT 600)
