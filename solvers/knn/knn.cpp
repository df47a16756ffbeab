// Adaptive routing solver "knn" (thesis Ch. 7.4): k-nearest-neighbour classification of the flown features (Fig. 7-14): the k nearest training truths vote for their best branch.
// Tree, training and evaluation are shared (areabench/solvers/routing_train.hpp).
#include "areabench/solvers/routing_train.hpp"

namespace areabench::solvers {

SolverInfo knn_info() {
  return routing_solver_info("knn", "adaptive routing: k-nearest-neighbour classification of the flown features (Fig. 7-14): the k nearest training truths vote for their best branch", routing::Rule::Knn);
}

}  // namespace areabench::solvers
