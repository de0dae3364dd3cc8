# A downstream ViSP project using the installed package: one find_package, one target.
cmake_minimum_required(VERSION 3.16)
project(downstream_sphere LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(VISPNMPC REQUIRED)
add_executable(downstream_sphere main.cpp)
target_link_libraries(downstream_sphere PRIVATE VISPNMPC::visp_nmpc_all)
