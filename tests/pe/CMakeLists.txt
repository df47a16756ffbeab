# test_pe: GoogleTest suite of areabench_pe / areabench_pe_ramio.
add_executable(test_pe
  test_ram_standard.cpp
  test_waveguides.cpp
  test_inputs.cpp
  test_tangent.cpp
  test_simd.cpp
)
target_link_libraries(test_pe PRIVATE areabench_pe areabench_pe_ramio areabench_core GTest::gtest_main)
target_compile_definitions(test_pe PRIVATE AREABENCH_PE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(test_pe PRIVATE -Wall -Wextra)
endif()
include(GoogleTest)
gtest_discover_tests(test_pe DISCOVERY_TIMEOUT 60)
