// Adaptive routing solver "static" (thesis Ch. 7.4): always the base path (the reference every policy is compared with).
// Tree, training and evaluation are shared (areabench/solvers/routing_train.hpp).
#include "areabench/solvers/routing_train.hpp"

namespace areabench::solvers {

SolverInfo static_route_info() {
  return routing_solver_info("static", "adaptive routing: always the base path (the reference every policy is compared with)", routing::Rule::Static);
}

}  // namespace areabench::solvers
