# Problems: instance + decision space + primary objective. Register new ones in src/registry.cpp.
# areabench_route: the on-board routing policy (routing/): no PE, no OA, so it can fly on a vehicle.
add_library(areabench_route STATIC routing/src/policy.cpp routing/src/json_reader.cpp)
target_include_directories(areabench_route PUBLIC routing/include)
target_link_libraries(areabench_route PUBLIC areabench_core PRIVATE nlohmann_json::nlohmann_json)
areabench_warnings(areabench_route)

add_library(areabench_problems STATIC src/path_problem.cpp src/linear_tl_path.cpp src/yoyo_params.cpp src/adaptive_routing.cpp src/registry.cpp
            fleet/src/fleet_model.cpp fleet/src/fleet_problem.cpp)
target_include_directories(areabench_problems PUBLIC include fleet/include)
target_link_libraries(areabench_problems PUBLIC areabench_core areabench_objectives areabench_route areabench_sim areabench_yoyo
                      PRIVATE nlohmann_json::nlohmann_json)
areabench_warnings(areabench_problems)
