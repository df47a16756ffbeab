#pragma once
// Helpers shared by the solvers of IntegerReal problems (ParamProblem: e.g. the yoyo controller's
// (p, gamma)). They score points only through problem.objective() and offer them to the context.
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "areabench/lru_cache.hpp"
#include "areabench/problem.hpp"
#include "areabench/solver.hpp"

namespace areabench::solvers {

// The ParamProblem behind p, else null.
ParamProblem* as_param_problem(Problem& p);
const ParamProblem* as_param_problem(const Problem& p);

// x with integer variables rounded and every variable clamped to its bounds.
std::vector<double> snap_params(const ParamProblem& p, std::vector<double> x);

// The grid of variable i refined `refine` times: refine - 1 evenly spaced values inserted between
// neighbours (integer variables rounded, duplicates dropped). refine = 1: the problem's grid.
std::vector<double> refined_grid(const ParamVariable& v, int refine);

// "p=20,gamma=0.5" (the form of --params and of the stats keys).
std::string params_label(const ParamProblem& p, const std::vector<double>& x);

// Scores x by the shared objective, once per distinct x (a memo inside the evaluator), and offers
// it to the context. Returns the objective value. The memo is an LRU table capped at
// `memo_bytes` (default: AREABENCH_MEMO_MB, 256 MB, about 10⁶ points of a 2-variable problem);
// a point evicted and asked again is scored again (and counted again by the objective).
class ParamEvaluator {
 public:
  ParamEvaluator(SolveContext& ctx, const ParamProblem& p, std::size_t memo_bytes = default_memo_bytes());
  double operator()(const std::vector<double>& x);
  // Points scored by the objective: the distinct points, unless the cap evicted a point that was
  // then asked again (it counts once per scoring).
  long long distinct() const { return distinct_; }
  long long memo_hits() const { return static_cast<long long>(memo_.stats().hits); }
  // Writes "f(p=..,gamma=..)" (objective unit) and "se(p=..,gamma=..)" (its standard error, when the
  // objective reports a ".std_error" figure) for every point in the memo: the grid the report
  // draws (every point scored unless the cap evicted some; then also "memo_evicted", their count).
  // When the problem gives paired samples (ParamProblem::samples) and the default point was
  // scored: "dse(p=..,gamma=..)", the standard error of f(x) − f(default point) paired over the
  // samples, sd(s(x) − s(x0)) / √T (0 at the default point itself).
  void write_stats(std::map<std::string, double>& stats) const;
  static std::size_t default_memo_bytes();

 private:
  struct Scored {
    double value = 0;
    double std_error = std::nan("");  // NaN: the objective reports no ".std_error"
    std::vector<double> samples;      // ParamProblem::samples (empty: none)
  };
  SolveContext& ctx_;
  const ParamProblem& p_;
  LruCache<std::vector<double>, Scored> memo_;
  long long distinct_ = 0;
};

}  // namespace areabench::solvers
