# GoogleTest suite and Google Benchmark programs. The tests of a module live beside it, in modules/<name>/test/; this
# folder holds what spans modules: benchmark/ (Google Benchmark programs), fuzz/ (libFuzzer targets and their corpus
# replays), install/ (a downstream project against the installed package), robustness/ (failure behaviour, Monte-Carlo
# smoke runs, command-line checks). Each folder adds its own tests with vispnmpc_add_gtest or add_test.
#
# Names: a test source is test<What>.cpp and its GoogleTest binary is named after it (testServoNMPC); a ctest that
# checks a program is <program>-<case> (tutorial-nmpc-quadrotor-stationary); GoogleTest cases are Suite.Test.
find_package(GTest REQUIRED)
include(GoogleTest)
if(VISPNMPC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# vispnmpc_add_gtest(<name> <sources...> LIBS <targets...>): a GoogleTest binary in build/bin, registered with ctest.
function(vispnmpc_add_gtest name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

vispnmpc_add_subdirectories()
foreach(_m sphere estimation quadrotor apriltag nmpc flight)
  if(EXISTS ${PROJECT_SOURCE_DIR}/modules/${_m}/test/CMakeLists.txt)
    add_subdirectory(${PROJECT_SOURCE_DIR}/modules/${_m}/test ${CMAKE_BINARY_DIR}/modules/${_m}/test)
  endif()
endforeach()

# The format check: every C++ file against .clang-format, no line over 120 columns (tools/check_format.sh).
find_program(VISPNMPC_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(VISPNMPC_CLANG_FORMAT)
  add_test(NAME format COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_format.sh ${VISPNMPC_CLANG_FORMAT})
  set_tests_properties(format PROPERTIES TIMEOUT 300)
else()
  message(WARNING "clang-format not found: the format check is not registered")
endif()
