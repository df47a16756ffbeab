# Tests: GoogleTest, one folder per area; each folder registers its own ctest entries.
set(AREABENCH_SOURCE_DIR ${PROJECT_SOURCE_DIR})
foreach(sub core pe solvers tl sim runner robustness routing)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
