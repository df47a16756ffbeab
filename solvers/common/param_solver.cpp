#include "areabench/solvers/param_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "areabench/limits.hpp"

namespace areabench::solvers {

ParamProblem* as_param_problem(Problem& p) {
  return p.has_space(DecisionSpace::IntegerReal) ? dynamic_cast<ParamProblem*>(&p) : nullptr;
}
const ParamProblem* as_param_problem(const Problem& p) {
  return p.has_space(DecisionSpace::IntegerReal) ? dynamic_cast<const ParamProblem*>(&p) : nullptr;
}

std::vector<double> snap_params(const ParamProblem& p, std::vector<double> x) {
  const auto& vars = p.variables();
  x.resize(vars.size());
  for (size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].integer) x[i] = std::round(x[i]);
    x[i] = std::clamp(x[i], vars[i].lower, vars[i].upper);
  }
  return x;
}

std::vector<double> refined_grid(const ParamVariable& v, int refine) {
  std::vector<double> out;
  const auto& g = v.grid;
  for (size_t i = 0; i < g.size(); ++i) {
    out.push_back(g[i]);
    if (i + 1 == g.size()) break;
    for (int k = 1; k < refine; ++k) {
      double x = g[i] + (g[i + 1] - g[i]) * k / refine;
      if (v.integer) x = std::round(x);
      else x = std::round(x * 1e9) / 1e9;  // 0.1 + 0.4*1/4 prints as 0.2, not 0.20000000000000004
      out.push_back(x);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string params_label(const ParamProblem& p, const std::vector<double>& x) {
  std::string s;
  const auto& vars = p.variables();
  for (size_t i = 0; i < vars.size() && i < x.size(); ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g", x[i]);
    s += (i ? "," : "") + vars[i].name + "=" + buf;
  }
  return s;
}

std::size_t ParamEvaluator::default_memo_bytes() {
  return static_cast<std::size_t>(std::min(limits().memo_mb * 1024.0 * 1024.0, 1e18));
}

ParamEvaluator::ParamEvaluator(SolveContext& ctx, const ParamProblem& p, std::size_t memo_bytes)
    : ctx_(ctx), p_(p), memo_(memo_bytes, [](const std::vector<double>& x, const Scored& r) {
        return sizeof(std::vector<double>) + x.capacity() * sizeof(double) + sizeof(Scored) + r.samples.capacity() * sizeof(double);
      }) {}

double ParamEvaluator::operator()(const std::vector<double>& x) {
  if (auto hit = memo_.get(x)) return hit->value;
  Solution s;
  s.params = x;
  Scored r;
  r.value = ctx_.problem().objective().evaluate(s);
  // The standard error now, while the objective's own memo surely holds the point.
  const std::string suffix = ".std_error";
  for (const auto& d : ctx_.problem().objective().details(s))
    if (d.name.size() > suffix.size() && d.name.compare(d.name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      r.std_error = d.value;
      break;
    }
  r.samples = p_.samples(x);
  memo_.put(x, r);
  ++distinct_;
  ctx_.offer(s, r.value);
  return r.value;
}

void ParamEvaluator::write_stats(std::map<std::string, double>& stats) const {
  const std::vector<double> x0 = snap_params(p_, p_.default_point());
  const std::vector<double>* s0 = nullptr;
  memo_.for_each([&](const std::vector<double>& x, const Scored& r) {
    if (x == x0 && r.samples.size() >= 2) s0 = &r.samples;
  });
  memo_.for_each([&](const std::vector<double>& x, const Scored& r) {
    const std::string label = params_label(p_, x);
    stats["f(" + label + ")"] = r.value;
    if (!std::isnan(r.std_error)) stats["se(" + label + ")"] = r.std_error;
    if (s0 && r.samples.size() == s0->size()) {
      const double n = static_cast<double>(s0->size());
      double mean = 0, ss = 0;
      for (size_t t = 0; t < s0->size(); ++t) mean += (r.samples[t] - (*s0)[t]) / n;
      for (size_t t = 0; t < s0->size(); ++t) ss += std::pow(r.samples[t] - (*s0)[t] - mean, 2);
      stats["dse(" + label + ")"] = std::sqrt(ss / (n - 1) / n);
    }
  });
  const long long evicted = memo_.stats().evictions;
  if (evicted > 0) stats["memo_evicted"] = static_cast<double>(evicted);
}

}  // namespace areabench::solvers
