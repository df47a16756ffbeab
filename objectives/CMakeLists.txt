# Shared objectives: every number a user sees is computed here.
add_subdirectory(oa)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pe/CMakeLists.txt)
  add_subdirectory(pe)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tl/CMakeLists.txt)
  add_subdirectory(tl)
endif()
add_subdirectory(sim)

# The objective registry: one line per objective in registry.cpp.
add_library(areabench_objectives STATIC registry.cpp)
target_link_libraries(areabench_objectives PUBLIC areabench_oa areabench_tl)
areabench_warnings(areabench_objectives)
