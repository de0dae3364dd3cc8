# vispnmpc_test_allocation: the heap allocation counter of the allocation-free tests (vpAllocationCounter.h). It
# interposes the C allocator of the binary that links it, so only test binaries link it.
add_library(vispnmpc_test_allocation STATIC vpAllocationCounter.cpp)
target_include_directories(vispnmpc_test_allocation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vispnmpc_test_allocation PRIVATE GTest::gtest)
target_compile_options(vispnmpc_test_allocation PRIVATE -Wall -Wextra)
