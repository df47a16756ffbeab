# Third-party libraries used inside solver .cpp files (found in cmake/Dependencies.cmake).
target_link_libraries(areabench_solvers PRIVATE Boost::headers NLopt::nlopt_cxx PkgConfig::IPOPT Pagmo::pagmo
                      areabench::ompl Threads::Threads)
