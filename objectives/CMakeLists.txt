# Shared objectives: every number a user sees is computed here. Each subfolder with a
# CMakeLists.txt is one library (oa, pe, tl, sim, ...); a new one is picked up without a line here.
file(GLOB _areabench_objective_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${_areabench_objective_dirs})
  if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()

# The objective registry: one line per objective in registry.cpp.
add_library(areabench_objectives STATIC registry.cpp)
target_link_libraries(areabench_objectives PUBLIC areabench_oa areabench_tl)
areabench_warnings(areabench_objectives)
