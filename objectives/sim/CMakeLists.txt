# areabench_sim: true oceans (truths), tracks, the vehicle simulator and its controllers (issue 9).
add_library(areabench_sim STATIC
  src/truth.cpp
  src/track.cpp
  src/vehicle.cpp
  src/relinearize.cpp
)
target_include_directories(areabench_sim PUBLIC include)
target_link_libraries(areabench_sim PUBLIC areabench_oa areabench_tl)
areabench_warnings(areabench_sim)
