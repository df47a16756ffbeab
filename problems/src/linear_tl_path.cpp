#include "linear_tl_path.hpp"

#include <stdexcept>

#include "areabench/oa/svp_variance.hpp"
#include "areabench/problems/path_problem.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/mc_tl.hpp"

namespace areabench {

namespace {

class LinearTlPathProblem : public ObjectivePathProblem {
 public:
  LinearTlPathProblem(const Instance& inst, const tl::JacobianOptions& jac, bool mc, tl::McOptions mc_opt)
      : ObjectivePathProblem("linear_tl_path", inst,
                             [jac](const Instance& i) { return std::make_unique<tl::LinearTlObjective>(i, jac); }),
        svp_(instance()),
        field_(jac.field) {
    if (mc) mc_ = std::make_unique<tl::McTlObjective>(instance(), mc_opt, field_);
  }

  std::vector<ObjectiveValue> report(const Solution& s) override {
    std::vector<ObjectiveValue> v = ObjectivePathProblem::report(s);
    const auto sv = svp_.details(s);
    v.insert(v.end(), sv.begin(), sv.end());
    if (mc_) {
      const auto m = mc_->details(s);
      v.insert(v.end(), m.begin(), m.end());
    }
    return require_finite(std::move(v));
  }

 private:
  oa::SvpVarianceObjective svp_;
  tl::Field field_;
  std::unique_ptr<tl::McTlObjective> mc_;
};

}  // namespace

namespace {
struct LinearTlPathOptions {
  tl::JacobianOptions jac;
  bool mc = false;
  tl::McOptions mc_opt;
};
const ParamSet<LinearTlPathOptions>& linear_tl_path_params() {
  static const ParamSet<LinearTlPathOptions> ps = [] {
    ParamSet<LinearTlPathOptions> s("linear_tl_path");
    s.include(tl::jacobian_params(), [](LinearTlPathOptions& o) -> tl::JacobianOptions& { return o.jac; });
    s.add("mc", &LinearTlPathOptions::mc, "report() adds the Monte-Carlo TL objective (mc_tl, expensive)");
    s.include(tl::mc_params(), [](LinearTlPathOptions& o) -> tl::McOptions& { return o.mc_opt; }, "mc_");
    return s;
  }();
  return ps;
}
}  // namespace

ProblemInfo linear_tl_path_info() {
  return {"linear_tl_path",
          "AUV path maximizing the linearised TLr variance reduction tr(W_TL A UR A^T) (Eq. 5.44), graph or "
          "continuous depths; mc=true also reports the Monte-Carlo value (Eq. 5.23, mc_* its parameters)",
          linear_tl_path_params().specs(),
          [](const Instance& inst) { return tl::has_acoustics(inst); },
          [](const Instance& inst, const Params& p) -> std::unique_ptr<Problem> {
            const LinearTlPathOptions o = linear_tl_path_params().read(p);
            return std::make_unique<LinearTlPathProblem>(inst, o.jac, o.mc, o.mc_opt);
          },
          "an acoustic set-up (the instance's \"acoustics\" object: source, frequency, TL grid; instances/README.md)",
          {DecisionSpace::GraphPath, DecisionSpace::ContinuousDepths}};
}

std::unique_ptr<PathProblem> make_linear_tl_path(const Instance& inst) {
  if (!tl::has_acoustics(inst))
    throw std::invalid_argument("problem 'linear_tl_path' does not apply to instance '" + inst.name +
                                "': it needs an acoustic set-up (the instance's \"acoustics\" object)");
  const LinearTlPathOptions o;  // the registered defaults
  return std::make_unique<LinearTlPathProblem>(inst, o.jac, o.mc, o.mc_opt);
}

}  // namespace areabench
