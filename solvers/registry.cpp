// Solver registrations: one line per solver. A solver lives in its own folder under solvers/
// (picked up by solvers/CMakeLists.txt) and exposes a SolverInfo factory declared here. The
// solvers of pagmo2, NLopt, OMPL and Ipopt register light entries (<folder>_info.cpp) whose
// factories load their plugin; each is absent when its AREABENCH_WITH_* option is OFF.
#include "areabench/registry.hpp"

namespace areabench::solvers {
SolverInfo exhaustive_info();
SolverInfo yoyo_info();
SolverInfo predetermined_info();
SolverInfo lookback_info();
SolverInfo greedy_info();
SolverInfo local_info();
#if AREABENCH_HAVE_GA
SolverInfo ga_info();
#endif
#if AREABENCH_HAVE_NLOPT
SolverInfo nlopt_info();
#endif
#if AREABENCH_HAVE_OMPL
SolverInfo ompl_info();
#endif
#if AREABENCH_HAVE_IPOPT
SolverInfo ipopt_info();
#endif
SolverInfo bnb_info();
SolverInfo grid_info();
SolverInfo lattice_info();
#if AREABENCH_HAVE_NLOPT_GAMMA
SolverInfo nlopt_gamma_info();
#endif
#if AREABENCH_HAVE_GA_MIXED
SolverInfo ga_mixed_info();
#endif
SolverInfo kernel_q_info();
SolverInfo knn_info();
SolverInfo static_route_info();
SolverInfo oracle_info();
SolverInfo replan_info();
SolverInfo rollout_info();
SolverInfo independent_info();
SolverInfo coordinate_descent_info();
SolverInfo fleet_exhaustive_info();
SolverInfo fleet_bnb_info();
}  // namespace areabench::solvers

namespace areabench {

void register_builtin_solvers(Registry<SolverInfo>& r) {
  r.add(solvers::exhaustive_info());
  r.add(solvers::yoyo_info());
  r.add(solvers::predetermined_info());
  r.add(solvers::lookback_info());
  r.add(solvers::greedy_info());
  r.add(solvers::local_info());
  // Optional dependencies (AREABENCH_WITH_* in the top CMakeLists.txt).
#if AREABENCH_HAVE_GA
  r.add(solvers::ga_info());
#endif
#if AREABENCH_HAVE_NLOPT
  r.add(solvers::nlopt_info());
#endif
#if AREABENCH_HAVE_OMPL
  r.add(solvers::ompl_info());
#endif
#if AREABENCH_HAVE_IPOPT
  r.add(solvers::ipopt_info());
#endif
  r.add(solvers::bnb_info());
  r.add(solvers::grid_info());
  r.add(solvers::lattice_info());
#if AREABENCH_HAVE_NLOPT_GAMMA
  r.add(solvers::nlopt_gamma_info());
#endif
#if AREABENCH_HAVE_GA_MIXED
  r.add(solvers::ga_mixed_info());
#endif
  r.add(solvers::kernel_q_info());
  r.add(solvers::knn_info());
  r.add(solvers::static_route_info());
  r.add(solvers::oracle_info());
  r.add(solvers::replan_info());
  r.add(solvers::rollout_info());
  r.add(solvers::independent_info());
  r.add(solvers::coordinate_descent_info());
  r.add(solvers::fleet_exhaustive_info());
  r.add(solvers::fleet_bnb_info());
}

}  // namespace areabench
