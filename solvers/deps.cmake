# Third-party libraries used inside solver .cpp files of areabench_solvers (found in
# cmake/Dependencies.cmake). pagmo2, NLopt, Ipopt and OMPL are linked by their plugins only
# (the plugin table in solvers/CMakeLists.txt), never by areabench_solvers.
target_link_libraries(areabench_solvers PRIVATE Boost::headers Threads::Threads)
