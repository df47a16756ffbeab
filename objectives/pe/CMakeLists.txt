# areabench_pe: split-step Padé parabolic-equation solver (RAM 1.5 compatible), no I/O.
add_library(areabench_pe STATIC
  src/input.cpp
  src/pade.cpp
  src/tridiag.cpp
  src/solver.cpp
  src/range_average.cpp
  src/tangent.cpp
)
add_library(areabench::pe ALIAS areabench_pe)
target_include_directories(areabench_pe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(areabench_pe PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)
target_compile_features(areabench_pe PUBLIC cxx_std_20)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # Plain complex arithmetic in the marching recurrences (no NaN-recovery library calls).
  target_compile_options(areabench_pe PRIVATE -Wall -Wextra -fcx-limited-range)
endif()

add_subdirectory(ramio)
