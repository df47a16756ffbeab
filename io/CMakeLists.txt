# areabench_io: real ocean data in (NetCDF sections, sound-speed equations, geo-reference) and
# vehicle / acoustic files out (waypoints, ram.in). The NetCDF reader is a plugin
# (plugins/netcdf.cpp, cmake/Plugins.cmake), loaded by the first read, so that areabench does not
# link libnetcdf (with HDF5, curl and TLS behind it, ~25 ms of start-up for every command).
add_library(areabench_io STATIC
  src/sound_speed.cpp
  src/geo.cpp
  src/netcdf.cpp
  src/section_import.cpp
  src/export.cpp
)
target_include_directories(areabench_io PUBLIC include)
target_link_libraries(areabench_io PUBLIC areabench_core nlohmann_json::nlohmann_json Eigen3::Eigen PRIVATE areabench_oa areabench_tl)
areabench_warnings(areabench_io)
# NetCDF is optional (AREABENCH_WITH_NETCDF): without it `import netcdf` exits 1 saying so; only
# src/netcdf.cpp knows. The plugin compiles geo.cpp (longitude wrapping) itself: it links
# areabench_core only, so that everything linking areabench_io can depend on it being built.
if(AREABENCH_WITH_NETCDF)
  pkg_check_modules(NETCDF QUIET IMPORTED_TARGET netcdf)
  areabench_require(NETCDF_FOUND "the NetCDF C library (or configure with -DAREABENCH_WITH_NETCDF=OFF)" "libnetcdf-dev")
  areabench_add_plugin(netcdf SOURCES plugins/netcdf.cpp src/geo.cpp LIBRARIES areabench_core PkgConfig::NETCDF)
  target_include_directories(areabench_plugin_netcdf PRIVATE include)
  add_dependencies(areabench_io areabench_plugin_netcdf)
endif()
set_source_files_properties(src/netcdf.cpp PROPERTIES COMPILE_DEFINITIONS
                            AREABENCH_WITH_NETCDF=$<BOOL:${AREABENCH_WITH_NETCDF}>)
