# areabench_pe_ramio: RAM 1.5 ram.in reader, tl.line / tl.grid writers.
add_library(areabench_pe_ramio STATIC src/ramio.cpp)
add_library(areabench::pe_ramio ALIAS areabench_pe_ramio)
target_include_directories(areabench_pe_ramio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(areabench_pe_ramio PUBLIC areabench_pe PRIVATE fmt::fmt areabench_core)  # core: errors.hpp, fileio.hpp
target_compile_features(areabench_pe_ramio PUBLIC cxx_std_20)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(areabench_pe_ramio PRIVATE -Wall -Wextra)
endif()
