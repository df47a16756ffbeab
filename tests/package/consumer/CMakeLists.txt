# A project outside the areabench tree that uses the installed package.
cmake_minimum_required(VERSION 3.25)
project(areabench_consumer LANGUAGES CXX)
find_package(areabench 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_compile_features(consumer PRIVATE cxx_std_20)
target_link_libraries(consumer PRIVATE areabench::all areabench::oa)
target_compile_definitions(consumer PRIVATE CONSUMER_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
