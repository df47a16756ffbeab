# test_io: sound-speed equations (published check values), NetCDF reading (CF axes, masks, bad
# input), the bundled Monterey section (re-import), waypoint and ram.in export (round trip).
set(_test_io_sources test_sound_speed.cpp test_export.cpp)
if(AREABENCH_WITH_NETCDF)
  list(APPEND _test_io_sources test_netcdf.cpp)
endif()
add_executable(test_io ${_test_io_sources})
target_link_libraries(test_io PRIVATE areabench_io areabench_all areabench_tl areabench_pe_ramio nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_io PRIVATE
  AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances"
  AREABENCH_CLI="$<TARGET_FILE:areabench>"
  AREABENCH_FERRET_DATA="/usr/share/ferret-vis/data")
add_dependencies(test_io areabench)
areabench_warnings(test_io)
gtest_discover_tests(test_io DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
