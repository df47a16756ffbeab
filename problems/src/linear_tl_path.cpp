#include "linear_tl_path.hpp"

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

ProblemInfo linear_tl_path_info() {
  std::vector<ParamSpec> params = tl::jacobian_param_specs();
  params.push_back({"mc", ParamType::Bool, "false", "report() adds the Monte-Carlo TL objective (mc_tl, expensive)"});
  params.push_back({"mc_truths", ParamType::Int, "4", "mc_tl truths T"});
  params.push_back({"mc_realizations", ParamType::Int, "50", "mc_tl realizations R per truth"});
  params.push_back({"mc_seed", ParamType::Int, "1", "mc_tl seed (common random numbers)"});
  return {"linear_tl_path",
          "AUV path maximizing the linearised TLr variance reduction tr(W_TL A UR A^T) (Eq. 5.44), graph or "
          "continuous depths; mc=true also reports the Monte-Carlo value (Eq. 5.23)",
          params,
          [](const Instance& inst) { return tl::has_acoustics(inst); },
          [](const Instance& inst, const Params& p) -> std::unique_ptr<Problem> {
            tl::McOptions mo;
            mo.truths = static_cast<int>(p.get_int("mc_truths"));
            mo.realizations = static_cast<int>(p.get_int("mc_realizations"));
            mo.seed = static_cast<std::uint64_t>(p.get_int("mc_seed"));
            return std::make_unique<LinearTlPathProblem>(inst, tl::jacobian_options(p), p.get_bool("mc"), mo);
          }};
}

}  // namespace areabench
