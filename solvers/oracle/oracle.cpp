// Adaptive routing solver "oracle" (thesis Ch. 7.4): the best candidate in hindsight per test truth (an upper bound no vehicle can reach).
// Tree, training and evaluation are shared (areabench/solvers/routing_train.hpp).
#include "areabench/solvers/routing_train.hpp"

namespace areabench::solvers {

SolverInfo oracle_info() {
  return routing_solver_info("oracle", "adaptive routing: the best candidate in hindsight per test truth (an upper bound no vehicle can reach)", routing::Rule::Oracle);
}

}  // namespace areabench::solvers
