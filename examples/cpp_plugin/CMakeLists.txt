# An areabench solver plugin built against the installed package (solvers/README.md):
#   cmake -S examples/cpp_plugin -B build-plugin -DCMAKE_PREFIX_PATH=<areabench prefix>
#   cmake --build build-plugin
#   <prefix>/bin/areabench solve instances/small.json --solver random_path --plugin build-plugin/areabench_solver_random_path.so
cmake_minimum_required(VERSION 3.25)
project(random_path_plugin LANGUAGES CXX)
find_package(areabench 0.1 REQUIRED)
areabench_add_solver_plugin(random_path SOURCES random_path.cpp)
