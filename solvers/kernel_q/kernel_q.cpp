// Adaptive routing solver "kernel_q" (thesis Ch. 7.4): kernel-weighted Q factors (Eq. 7.8): argmin_u of the normalised exp(-d^2/L) average of training Q plus a conservatism h off the base path.
// Tree, training and evaluation are shared (areabench/solvers/routing_train.hpp).
#include "areabench/solvers/routing_train.hpp"

namespace areabench::solvers {

SolverInfo kernel_q_info() {
  return routing_solver_info("kernel_q", "adaptive routing: kernel-weighted Q factors (Eq. 7.8): argmin_u of the normalised exp(-d^2/L) average of training Q plus a conservatism h off the base path", routing::Rule::KernelQ);
}

}  // namespace areabench::solvers
