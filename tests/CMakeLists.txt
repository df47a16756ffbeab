# Tests: GoogleTest, one folder per area; each folder with a CMakeLists.txt registers its own ctest
# entries and is picked up without a line here.
set(AREABENCH_SOURCE_DIR ${PROJECT_SOURCE_DIR})
file(GLOB _areabench_test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${_areabench_test_dirs})
  if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
