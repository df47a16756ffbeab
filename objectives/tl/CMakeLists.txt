# areabench_tl: instance -> PE adapter, A = dTLr/dc (tangent-linear / finite differences, cached),
# the linearised-TL and Monte-Carlo TL objectives, a-priori TL variance maps.
find_package(Threads REQUIRED)
add_library(areabench_tl STATIC
  src/setup.cpp
  src/jacobian.cpp
  src/linear_tl.cpp
  src/mc_tl.cpp
  src/maps.cpp
)
target_include_directories(areabench_tl PUBLIC include)
target_link_libraries(areabench_tl PUBLIC areabench_oa areabench_pe PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
areabench_warnings(areabench_tl)
