# GoogleTest suite and Google Benchmark programs. Each sub-folder adds its own tests with vispnmpc_add_gtest.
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
