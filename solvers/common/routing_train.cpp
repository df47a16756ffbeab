#include "areabench/solvers/routing_train.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/problems/path_problem.hpp"
#include "areabench/solvers/baselines.hpp"
#include "areabench/solvers/lookback.hpp"
#include "areabench/solvers/path_solver.hpp"
#include "areabench/version.hpp"

namespace areabench::solvers {

using json = nlohmann::json;

namespace {

// One declaration per parameter (core/include/areabench/params.hpp), per rule: the training
// parameters only where they mean something.
ParamSet<RoutingTrainOptions> make_params(routing::Rule rule) {
  ParamSet<RoutingTrainOptions> s(routing::to_string(rule));
  s.add("candidates", &RoutingTrainOptions::candidates,
        "generated tree: base path + candidates-1 branches (thesis Fig. 9-15: 6); the instance's routing block overrides")
      .range(1, 1000);
  s.add("offset", &RoutingTrainOptions::offset_levels, "generated branches: graph levels off the base path").range(1, 1000);
  s.add("length", &RoutingTrainOptions::length_stages, "generated branches: segments flown off the base before rejoining it")
      .range(1, 10000);
  s.add("lookback_n", &RoutingTrainOptions::lookback_n, "base path: n-step look-back on linear_tl_path").range(0, 10000);
  s.add("base", &RoutingTrainOptions::base,
        "base path: auto (the instance's routing.base_path_m, else the look-back) | lookback | yoyo | predetermined (the path "
        "baselines, for the Fig. 9-15 bars) | best (the smallest mean terminal cost of instance / look-back / predetermined / "
        "yoyo on validation truths t = 2000000 + i)")
      .choices({"auto", "lookback", "yoyo", "predetermined", "best"});
  s.add("validation_truths", &RoutingTrainOptions::validation_truths,
        "base=best: validation truths scoring the non-adaptive paths (t = 2000000 + i, disjoint from test and training)")
      .range(1, 1000000);
  if (rule == routing::Rule::KernelQ || rule == routing::Rule::Knn) {
    s.add("T_train", &RoutingTrainOptions::train_truths, "training truths (t = 1000000 + i, disjoint from the test truths)")
        .range(2, 1000000);
    s.add("g", &RoutingTrainOptions::groups, "feature groups per flown segment (CTD samples averaged per group)").range(1, 10000);
    s.add("window", &RoutingTrainOptions::window, "segments of history in the features (0: every flown segment)").range(0, 10000);
    s.add("h", &RoutingTrainOptions::h, "conservatism: added to every non-base child, relative to the base child's mean training Q")
        .range(0, 1e6);
  }
  if (rule == routing::Rule::KernelQ || rule == routing::Rule::Knn) {
    s.add("features", &RoutingTrainOptions::features,
          "distance space: raw (the CTD segment features, thesis Ch. 7.4) | posterior (per child the posterior mean of the "
          "sound speed on its next and on its later segments given the flown features: best linear predictor on the "
          "training truths, standardised) | both (raw and posterior)")
        .choices({"raw", "posterior", "both"});
    s.add("ridge", &RoutingTrainOptions::ridge,
          "posterior features: ridge added to the diagonal of the raw features' training correlation matrix")
        .range(1e-6, 1e6);
  }
  if (rule == routing::Rule::KernelQ)
    s.add("L", &RoutingTrainOptions::L,
          "kernel width of f(d) = exp(-d^2/L), standardised feature units^2; 0: leave-one-out choice per node")
        .range(0, 1e12);
  if (rule == routing::Rule::Knn)
    s.add("k", &RoutingTrainOptions::k, "nearest neighbours voting; 0: leave-one-out choice per node").range(0, 1000000);
  if (rule == routing::Rule::Replan || rule == routing::Rule::Rollout)
    s.add("R", &RoutingTrainOptions::plan_realizations,
          "MC posterior realizations per planning estimate (per candidate and decision; rollout: per completion)")
        .range(2, 100000);
  if (rule == routing::Rule::Replan || rule == routing::Rule::Rollout)
    s.add("prior", &RoutingTrainOptions::plan_prior,
          "planning prior: oa (the OA prior, whose mean has no regimes) | mixture (the truths' generative prior: one OA "
          "prior per routing.truth_regimes shift, weighted by the flown data's likelihood; = oa without regimes)")
        .choices({"oa", "mixture"});
  if (rule == routing::Rule::Rollout)
    s.add("M", &RoutingTrainOptions::completions, "posterior-predictive completions of the future data per child").range(1, 100000);
  if (rule == routing::Rule::Replan)
    s.add("M", &RoutingTrainOptions::replan_completions,
          "posterior-predictive completions of the future data per candidate (0: certainty equivalence, the future data "
          "at their predictive mean; M > 0: each candidate's cost averaged over M draws)")
        .range(0, 100000);
  return s;
}

const ParamSet<RoutingTrainOptions>& params_of(routing::Rule rule) {
  static const ParamSet<RoutingTrainOptions> sets[] = {make_params(routing::Rule::KernelQ), make_params(routing::Rule::Knn),
                                                       make_params(routing::Rule::Static), make_params(routing::Rule::Oracle),
                                                       make_params(routing::Rule::Replan), make_params(routing::Rule::Rollout)};
  return sets[static_cast<int>(rule)];
}

}  // namespace

std::vector<ParamSpec> routing_param_specs(routing::Rule rule) { return params_of(rule).specs(); }

RoutingTrainOptions routing_options(routing::Rule rule, const Params& p) {
  RoutingTrainOptions o = params_of(rule).read(p);
  o.rule = rule;
  return o;
}

std::vector<std::vector<double>> generate_branches(const Instance& inst, const std::vector<double>& base,
                                                   const std::vector<int>& stages, const std::vector<int>& offsets,
                                                   int length, int max_count) {
  const PathGraph g(inst);
  const auto& lv = g.levels_m();
  const int N = g.stages(), nl = static_cast<int>(lv.size());
  std::vector<std::vector<double>> out;
  auto level_of = [&](double z) {
    int best = 0;
    for (int j = 1; j < nl; ++j)
      if (std::abs(lv[j] - z) < std::abs(lv[best] - z)) best = j;
    return best;
  };
  auto feasible = [&](const std::vector<double>& z) {
    try {
      g.nodes_of(z);
      return true;
    } catch (const InfeasibleSolution&) {
      return false;
    }
  };
  for (int s : stages)
    for (int off : offsets) {
      if (static_cast<int>(out.size()) >= max_count) return out;
      std::vector<double> z = base;
      for (int j = s + 1; j <= std::min(N, s + length); ++j) z[j] = lv[std::clamp(level_of(base[j]) + off, 0, nl - 1)];
      if (z == base || std::find(out.begin(), out.end(), z) != out.end() || !feasible(z)) continue;
      out.push_back(std::move(z));
    }
  return out;
}

namespace {

struct OutOfBudget {};

json stream_json(const StreamInfo& s) {
  return {{"stream", to_string(s.stream)},
          {"seeding", to_string(s.seeding)},
          {"key", s.key},
          {"seed", s.seed},
          {"first_truth", s.first}};
}

// The non-adaptive path of a base source: "instance" (routing.base_path_m), "lookback" (n-step
// look-back on linear_tl_path), "yoyo", "predetermined" (the path baselines).
std::vector<double> base_path_of(SolveContext& ctx, const Instance& inst, const std::string& source, int lookback_n) {
  if (source == "instance") return inst.routing.value_or(RoutingSpec{}).base_path_m;
  if (source == "yoyo" || source == "predetermined") {
    const PathGraph g(inst);
    return source == "yoyo" ? yoyo_path(g) : predetermined_path(g, inst);
  }
  auto sub = make_linear_tl_path(inst);
  PathProblem* pp = sub.get();
  SolveOptions so;
  so.budget = ctx.options().budget;
  SolveContext sctx(*sub, so);
  LookbackOptions lo;
  lo.n = lookback_n;
  const LookbackResult r = lookback_path(sctx, *pp, lo);
  if (!r.complete) throw std::runtime_error("routing base path: the look-back ran out of budget");
  return r.depths_m;
}

std::string source_label(const std::string& source, int lookback_n) {
  return source == "lookback" ? "lookback:n=" + std::to_string(lookback_n) : source;
}

}  // namespace

RoutingTree build_tree(SolveContext& ctx, AdaptiveRoutingProblem& p, const RoutingTrainOptions& o) {
  const Instance& inst = p.instance();
  const int N = inst.stages();
  RoutingTree t;
  const RoutingSpec spec = inst.routing.value_or(RoutingSpec{});
  std::string source = o.base;
  if (o.base == "auto") source = spec.base_path_m.empty() ? "lookback" : "instance";
  std::vector<double> base;
  if (o.base == "best") {
    // The strongest non-adaptive path on validation truths t = kValidationTruthBase + i (disjoint
    // from the test truths 0.. and the training truths kTrainTruthBase..): every candidate flown
    // statically, the problem's terminal cost, smallest mean wins (ties: the first listed).
    std::vector<std::string> names;
    std::vector<std::vector<double>> paths;
    for (const std::string s : {"instance", "lookback", "predetermined", "yoyo"}) {
      if (s == "instance" && spec.base_path_m.empty()) continue;
      std::vector<double> z = base_path_of(ctx, inst, s, o.lookback_n);
      try {
        p.check_candidates({z});
      } catch (const InfeasibleSolution& e) {
        if (s == "instance")
          throw InputError(inst.file, "routing.base_path_m", std::string("expected a path on the graph: ") + e.what());
        throw;
      }
      names.push_back(source_label(s, o.lookback_n));
      paths.push_back(std::move(z));
    }
    // Equal paths (e.g. look-back = predetermined) are flown once: the first name keeps them.
    std::vector<std::vector<double>> distinct;
    std::vector<int> index_of(paths.size());
    for (size_t i = 0; i < paths.size(); ++i) {
      auto it = std::find(distinct.begin(), distinct.end(), paths[i]);
      index_of[i] = static_cast<int>(it - distinct.begin());
      if (it == distinct.end()) distinct.push_back(paths[i]);
    }
    const RoutingSimulation v = p.simulate(distinct, o.groups, TruthStream::Validation, o.validation_truths, [&](int, int) {
      if (ctx.out_of_budget()) throw OutOfBudget{};
    });
    json scored = json::array();
    int best = -1;
    std::vector<double> mean(paths.size()), se(paths.size());
    for (size_t i = 0; i < paths.size(); ++i) {
      const int c = index_of[i];
      double m = 0, ss = 0;
      for (int tt = 0; tt < v.truths; ++tt) m += v.c(tt, c);
      m /= v.truths;
      for (int tt = 0; tt < v.truths; ++tt) ss += (v.c(tt, c) - m) * (v.c(tt, c) - m);
      mean[i] = m;
      se[i] = v.truths >= 2 ? std::sqrt(ss / (v.truths - 1) / v.truths) : 0.0;
      if (best < 0 || m < mean[best]) best = static_cast<int>(i);
    }
    for (size_t i = 0; i < paths.size(); ++i)
      scored.push_back({{"base", names[i]}, {"path_m", paths[i]}, {"mean", mean[i]}, {"se", se[i]}});
    source = names[best].rfind("lookback", 0) == 0 ? "lookback" : names[best];
    base = paths[best];
    t.base_selection_json = json{{"rule", "best mean terminal cost over the validation truths"},
                                 {"validation_truths", o.validation_truths},
                                 {"first_truth", v.stream.first},
                                 {"stream", stream_json(v.stream)},
                                 {"terminal_cost", p.terminal_cost_kind()},
                                 {"unit", p.unit()},
                                 {"seconds", v.seconds},
                                 {"candidates", scored},
                                 {"chosen", names[best]}}
                                .dump();
  } else {
    base = base_path_of(ctx, inst, source, o.lookback_n);
  }
  t.base_source = source_label(source, o.lookback_n);
  t.candidates.push_back(base);
  try {
    p.check_candidates({base});
  } catch (const InfeasibleSolution& e) {
    throw InputError(inst.file, "routing.base_path_m", std::string("expected a path on the graph: ") + e.what());
  }
  // The instance's explicit branches leave and rejoin its own base path (routing.base_path_m);
  // spliced into another base (base=yoyo / predetermined / lookback) they need not be paths at
  // all, so that base gets the generated branches below.
  if (!spec.branches.empty() && t.base_source == "instance") {
    for (size_t i = 0; i < spec.branches.size(); ++i) {
      const auto& b = spec.branches[i];
      std::vector<double> z = base;
      for (size_t j = 0; j < b.depths_m.size(); ++j) z[b.stage + 1 + j] = b.depths_m[j];
      try {
        p.check_candidates({z});
      } catch (const InfeasibleSolution& e) {
        throw InputError(inst.file, "routing.branches[" + std::to_string(i) + "]",
                         std::string("expected a branch that stays on the graph and rejoins the base path: ") + e.what());
      }
      if (std::find(t.candidates.begin(), t.candidates.end(), z) != t.candidates.end())
        throw InputError(inst.file, "routing.branches[" + std::to_string(i) + "]", "expected a branch that differs from the base path and the other branches");
      t.candidates.push_back(std::move(z));
    }
    return t;
  }
  const bool user = !spec.decision_stages.empty() || !spec.offset_levels.empty() || spec.length_stages > 0;
  const int len = spec.length_stages > 0 ? spec.length_stages : o.length_stages;
  std::vector<int> offsets = spec.offset_levels;
  if (offsets.empty()) offsets = {o.offset_levels, -o.offset_levels};
  std::vector<int> stages = spec.decision_stages;
  int cap = user ? std::numeric_limits<int>::max() : o.candidates - 1;
  if (stages.empty()) {
    // candidates-1 branches at evenly spaced waypoints 1..N-1, offsets alternating, so each
    // decision node has one branch; a blocked offset falls back to the other sign, then to 2x.
    const int nb = std::max(0, o.candidates - 1);
    std::vector<std::vector<double>> extra;
    for (int b = 0; b < nb; ++b) {
      const int s = N <= 2 ? 1 : 1 + static_cast<int>(std::lround(static_cast<double>(b) * (N - 2) / std::max(1, nb - 1)));
      const int sign = b % 2 == 0 ? 1 : -1;
      for (int off : {sign * o.offset_levels, -sign * o.offset_levels, 2 * sign * o.offset_levels, -2 * sign * o.offset_levels}) {
        auto br = generate_branches(inst, base, {std::min(s, N - 1)}, {off}, len, 1);
        if (!br.empty() && std::find(t.candidates.begin(), t.candidates.end(), br[0]) == t.candidates.end() &&
            std::find(extra.begin(), extra.end(), br[0]) == extra.end()) {
          extra.push_back(br[0]);
          break;
        }
      }
    }
    for (auto& e : extra) t.candidates.push_back(std::move(e));
    return t;
  }
  for (auto& e : generate_branches(inst, base, stages, offsets, len, cap)) t.candidates.push_back(std::move(e));
  return t;
}

namespace {

// LOO loss of one node's rule at one setting: mean over training truths of Q^i(chosen without i).
struct NodeData {
  int T = 0, d = 0, C = 0, ref = 0;
  std::vector<double> x;   // T x d standardised
  std::vector<double> q;   // T x C
  std::vector<double> D;   // T x T squared distances
  double penalty = 0;
};

int kernel_choice(const NodeData& n, int i, double L) {
  double dmin = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n.T; ++j)
    if (j != i) dmin = std::min(dmin, n.D[static_cast<size_t>(i) * n.T + j]);
  std::vector<double> s(n.C, 0.0);
  double ws = 0;
  for (int j = 0; j < n.T; ++j) {
    if (j == i) continue;
    const double w = std::exp(-(n.D[static_cast<size_t>(i) * n.T + j] - dmin) / L);
    ws += w;
    for (int u = 0; u < n.C; ++u) s[u] += w * n.q[static_cast<size_t>(j) * n.C + u];
  }
  int best = n.ref;
  for (int u = 0; u < n.C; ++u) {
    s[u] = s[u] / ws + (u == n.ref ? 0.0 : n.penalty);
    if (s[u] < s[best]) best = u;
  }
  return best;
}

// Solves (A) X = B in place for a symmetric positive definite n x n A (row-major) and n x m B
// (Cholesky); false when A is not positive definite.
bool spd_solve(std::vector<double> A, int n, std::vector<double>& B, int m) {
  for (int j = 0; j < n; ++j) {
    double d = A[static_cast<size_t>(j) * n + j];
    for (int k = 0; k < j; ++k) d -= A[static_cast<size_t>(j) * n + k] * A[static_cast<size_t>(j) * n + k];
    if (!(d > 0)) return false;
    d = std::sqrt(d);
    A[static_cast<size_t>(j) * n + j] = d;
    for (int i = j + 1; i < n; ++i) {
      double s = A[static_cast<size_t>(i) * n + j];
      for (int k = 0; k < j; ++k) s -= A[static_cast<size_t>(i) * n + k] * A[static_cast<size_t>(j) * n + k];
      A[static_cast<size_t>(i) * n + j] = s / d;
    }
  }
  for (int c = 0; c < m; ++c) {
    for (int i = 0; i < n; ++i) {
      double s = B[static_cast<size_t>(i) * m + c];
      for (int k = 0; k < i; ++k) s -= A[static_cast<size_t>(i) * n + k] * B[static_cast<size_t>(k) * m + c];
      B[static_cast<size_t>(i) * m + c] = s / A[static_cast<size_t>(i) * n + i];
    }
    for (int i = n - 1; i >= 0; --i) {
      double s = B[static_cast<size_t>(i) * m + c];
      for (int k = i + 1; k < n; ++k) s -= A[static_cast<size_t>(k) * n + i] * B[static_cast<size_t>(k) * m + c];
      B[static_cast<size_t>(i) * m + c] = s / A[static_cast<size_t>(i) * n + i];
    }
  }
  return true;
}

// Posterior-mean features of a node (features=posterior / both). Targets per child u, on the
// lowest-index candidate through u: the mean sound speed of its segment k+1 and (if any) the mean
// over its segments k+2..N (m/s; each segment's group features averaged). Their best linear
// predictor from the standardised raw features x (T x d) on the training truths, ridge on the
// correlation matrix: y^ = ȳ + Bᵀx, B = (XᵀX/(T-1) + ridge·I)⁻¹ XᵀY/(T-1); each predicted
// feature is divided by its training sd, so the rows of `proj` (e x d) give standardised features.
// Under a Gaussian prior the posterior variance does not depend on the data values, so it is not a
// feature: the summary (prior sd, residual sd, R² on the training truths) goes to `info`.
// The map is fitted on all training truths, also the one a leave-one-out step holds out.
void posterior_projection(const RoutingSimulation& sim, const routing::DecisionNode& node, int N, int g,
                          const std::vector<double>& x, int T, int d, double ridge, const std::vector<std::vector<double>>& cands,
                          std::vector<double>& proj, std::vector<double>& z, json& info) {
  struct Target {
    int child = 0;
    std::string what;
    std::vector<int> segs;
  };
  std::vector<Target> tg;
  const int k = node.stage;
  for (int u = 0; u < node.child_count(); ++u) {
    const int c = *std::min_element(node.child_candidates[u].begin(), node.child_candidates[u].end());
    auto seg = [&](int s) {
      const int si = sim.segment_index(s, cands[c][s - 1], cands[c][s]);
      if (si < 0) throw std::logic_error("routing training: a candidate segment was not simulated");
      return si;
    };
    tg.push_back({u, "segment " + std::to_string(k + 1), {seg(k + 1)}});
    if (k + 2 <= N) {
      Target far{u, "segments " + std::to_string(k + 2) + ".." + std::to_string(N), {}};
      for (int s = k + 2; s <= N; ++s) far.segs.push_back(seg(s));
      tg.push_back(std::move(far));
    }
  }
  const int e = static_cast<int>(tg.size());
  std::vector<double> Y(static_cast<size_t>(T) * e, 0.0), ymean(e, 0.0);
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < e; ++j) {
      double s = 0;
      for (int si : tg[j].segs) {
        const double* f = sim.segment_features(t, si);
        for (int q = 0; q < g; ++q) s += f[q] / g;
      }
      Y[static_cast<size_t>(t) * e + j] = s / tg[j].segs.size();
      ymean[j] += Y[static_cast<size_t>(t) * e + j] / T;
    }
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < e; ++j) Y[static_cast<size_t>(t) * e + j] -= ymean[j];
  const double den = std::max(1, T - 1);
  std::vector<double> A(static_cast<size_t>(d) * d, 0.0), B(static_cast<size_t>(d) * e, 0.0);
  for (int t = 0; t < T; ++t) {
    const double* xt = x.data() + static_cast<size_t>(t) * d;
    for (int a = 0; a < d; ++a) {
      for (int b = 0; b < d; ++b) A[static_cast<size_t>(a) * d + b] += xt[a] * xt[b] / den;
      for (int j = 0; j < e; ++j) B[static_cast<size_t>(a) * e + j] += xt[a] * Y[static_cast<size_t>(t) * e + j] / den;
    }
  }
  for (int a = 0; a < d; ++a) A[static_cast<size_t>(a) * d + a] += ridge;
  if (!spd_solve(A, d, B, e)) throw std::runtime_error("routing training: the ridge-regularised feature covariance is not positive definite");
  proj.assign(static_cast<size_t>(e) * d, 0.0);
  z.assign(static_cast<size_t>(T) * e, 0.0);
  info = json::array();
  for (int j = 0; j < e; ++j) {
    std::vector<double> pred(T, 0.0);
    double vp = 0, vy = 0, vr = 0;
    for (int t = 0; t < T; ++t) {
      for (int a = 0; a < d; ++a) pred[t] += B[static_cast<size_t>(a) * e + j] * x[static_cast<size_t>(t) * d + a];
      const double y = Y[static_cast<size_t>(t) * e + j];
      vp += pred[t] * pred[t] / den;
      vy += y * y / den;
      vr += (y - pred[t]) * (y - pred[t]) / den;
    }
    // A predictor that never varies carries no information: scale 1 keeps it harmless (all zero).
    const double sd = std::sqrt(vp) > 1e-9 * (1 + std::abs(ymean[j])) ? std::sqrt(vp) : 1.0;
    for (int a = 0; a < d; ++a) proj[static_cast<size_t>(j) * d + a] = B[static_cast<size_t>(a) * e + j] / sd;
    for (int t = 0; t < T; ++t) z[static_cast<size_t>(t) * e + j] = pred[t] / sd;
    info.push_back({{"child", tg[j].child},
                    {"target", "mean sound speed of " + tg[j].what},
                    {"prior_mean_m_s", ymean[j]},
                    {"prior_sd_m_s", std::sqrt(vy)},
                    {"posterior_sd_m_s", std::sqrt(vr)},
                    {"r2", vy > 0 ? 1 - vr / vy : 0.0}});
  }
}

int knn_choice(const NodeData& n, int i, int k, const std::vector<int>& order) {
  std::vector<double> votes(n.C, 0.0);
  for (int r = 0; r < k && r < static_cast<int>(order.size()); ++r) {
    const double* q = n.q.data() + static_cast<size_t>(order[r]) * n.C;
    int best = n.ref;
    for (int u = 0; u < n.C; ++u)
      if (u != n.ref && q[u] + n.penalty < q[best] + (best == n.ref ? 0.0 : n.penalty)) best = u;
    votes[best] += 1;
  }
  (void)i;
  int c = n.ref;
  for (int u = 0; u < n.C; ++u)
    if (votes[u] > votes[c]) c = u;
  return c;
}

}  // namespace

routing::Policy train_policy(const RoutingSimulation& sim, const std::vector<std::vector<double>>& cands,
                             const Instance& inst, const RoutingTrainOptions& o) {
  routing::Policy p;
  p.rule = o.rule;
  p.groups = o.groups;
  p.window = o.window;
  p.h = o.h;
  p.space = o.rule == routing::Rule::KernelQ || o.rule == routing::Rule::Knn ? routing::parse_feature_space(o.features)
                                                                              : routing::FeatureSpace::Raw;
  p.stage_spacing_m = inst.graph.stage_spacing_m;
  p.sample_spacing_m = inst.auv.sample_spacing_m();
  p.depth_tolerance_m = std::max(0.5, 0.25 * inst.graph.level_spacing_m);
  p.candidates = cands;
  p.nodes = routing::tree_nodes(cands, o.window);
  const int T = sim.truths, g = o.groups;
  json cv = json::array();
  for (auto& node : p.nodes) {
    NodeData nd;
    nd.T = T;
    nd.C = node.child_count();
    nd.ref = node.reference;
    nd.d = (node.stage - node.first_segment + 1) * g;
    // Raw features along the node's prefix, then training mean and sd per feature.
    std::vector<double> raw(static_cast<size_t>(T) * nd.d);
    for (int t = 0; t < T; ++t)
      for (int s = node.first_segment, off = 0; s <= node.stage; ++s, off += g) {
        const int si = sim.segment_index(s, node.prefix_m[s - 1], node.prefix_m[s]);
        if (si < 0) throw std::logic_error("routing training: a prefix segment was not simulated");
        const double* f = sim.segment_features(t, si);
        std::copy(f, f + g, raw.begin() + static_cast<size_t>(t) * nd.d + off);
      }
    node.feature_mean.assign(nd.d, 0.0);
    node.feature_sd.assign(nd.d, 0.0);
    for (int j = 0; j < nd.d; ++j) {
      double m = 0, ss = 0;
      for (int t = 0; t < T; ++t) m += raw[static_cast<size_t>(t) * nd.d + j];
      m /= T;
      for (int t = 0; t < T; ++t) ss += std::pow(raw[static_cast<size_t>(t) * nd.d + j] - m, 2);
      node.feature_mean[j] = m;
      // A feature that never varies carries no information: sd 1 keeps it harmless.
      const double sd = std::sqrt(ss / std::max(1, T - 1));
      node.feature_sd[j] = sd > 1e-9 * (1 + std::abs(m)) ? sd : 1.0;
    }
    nd.x.resize(raw.size());
    for (int t = 0; t < T; ++t)
      for (int j = 0; j < nd.d; ++j)
        nd.x[static_cast<size_t>(t) * nd.d + j] = (raw[static_cast<size_t>(t) * nd.d + j] - node.feature_mean[j]) / node.feature_sd[j];
    json posterior;
    if (p.space != routing::FeatureSpace::Raw) {
      std::vector<double> z;
      posterior_projection(sim, node, static_cast<int>(cands[0].size()) - 1, g, nd.x, T, nd.d, o.ridge, cands, node.projection, z,
                           posterior);
      node.projected = static_cast<int>(posterior.size());
      node.raw_in_space = p.space == routing::FeatureSpace::Both;
      const int e = node.projected, d0 = nd.d, dd = node.space_dims();
      std::vector<double> v(static_cast<size_t>(T) * dd);
      for (int t = 0; t < T; ++t) {
        const double* xt = nd.x.data() + static_cast<size_t>(t) * d0;
        double* vt = v.data() + static_cast<size_t>(t) * dd;
        const int off = node.raw_in_space ? d0 : 0;
        if (node.raw_in_space) std::copy(xt, xt + d0, vt);
        std::copy(z.begin() + static_cast<long>(t) * e, z.begin() + static_cast<long>(t + 1) * e, vt + off);
      }
      nd.x = std::move(v);
      nd.d = dd;
    }
    // Q factors with one sample per truth (Eq. 7.2): Q_{N-1} = g_N of the candidate (Eq. 7.6),
    // Q_k(u) = min over continuations (Eq. 7.7) = min over the candidates through child u.
    nd.q.assign(static_cast<size_t>(T) * nd.C, 0.0);
    double qs = 0;
    for (int t = 0; t < T; ++t) {
      for (int u = 0; u < nd.C; ++u) {
        double m = std::numeric_limits<double>::infinity();
        for (int c : node.child_candidates[u]) m = std::min(m, sim.c(t, c));
        nd.q[static_cast<size_t>(t) * nd.C + u] = m;
      }
      qs += nd.q[static_cast<size_t>(t) * nd.C + nd.ref];
    }
    node.q_scale = qs / T;
    nd.penalty = o.h * node.q_scale;
    nd.D.assign(static_cast<size_t>(T) * T, 0.0);
    for (int a = 0; a < T; ++a)
      for (int b = a + 1; b < T; ++b) {
        double s = 0;
        for (int j = 0; j < nd.d; ++j) s += std::pow(nd.x[static_cast<size_t>(a) * nd.d + j] - nd.x[static_cast<size_t>(b) * nd.d + j], 2);
        nd.D[static_cast<size_t>(a) * T + b] = nd.D[static_cast<size_t>(b) * T + a] = s;
      }
    json cvn = {{"stage", node.stage}};
    if (!posterior.is_null()) cvn["posterior_features"] = {{"space", routing::to_string(p.space)}, {"ridge", o.ridge}, {"targets", posterior}};
    node.L = o.L > 0 ? o.L : std::max(1, nd.d);
    node.k = o.k > 0 ? o.k : std::min(5, T - 1);
    if (o.rule == routing::Rule::KernelQ && o.L == 0 && T >= 3) {
      // Leave-one-out over L = d x {0.02 .. 1000}: the realised Q of the held-out truth.
      double best = std::numeric_limits<double>::infinity();
      json tried = json::array();
      for (double f : {0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 1000.0}) {
        const double L = f * std::max(1, nd.d);
        double loss = 0;
        for (int i = 0; i < T; ++i) loss += nd.q[static_cast<size_t>(i) * nd.C + kernel_choice(nd, i, L)];
        loss /= T;
        tried.push_back({{"L", L}, {"loo_q", loss}});
        // The smallest loss wins; an equal loss goes to the larger (smoother) L.
        if (loss <= best * (1 + 1e-12)) {
          best = std::min(best, loss);
          node.L = L;
        }
      }
      cvn["kernel_loo"] = tried;
    }
    if (o.rule == routing::Rule::Knn && o.k == 0 && T >= 3) {
      double best = std::numeric_limits<double>::infinity();
      json tried = json::array();
      std::vector<std::vector<int>> order(T);
      for (int i = 0; i < T; ++i) {
        for (int j = 0; j < T; ++j)
          if (j != i) order[i].push_back(j);
        std::stable_sort(order[i].begin(), order[i].end(), [&](int a, int b) {
          return nd.D[static_cast<size_t>(i) * T + a] < nd.D[static_cast<size_t>(i) * T + b];
        });
      }
      for (int k : {1, 3, 5, 7, 9, 15, 25}) {
        if (k > T - 1) break;
        double loss = 0;
        for (int i = 0; i < T; ++i) loss += nd.q[static_cast<size_t>(i) * nd.C + knn_choice(nd, i, k, order[i])];
        loss /= T;
        tried.push_back({{"k", k}, {"loo_q", loss}});
        if (loss < best * (1 - 1e-12)) {
          best = loss;
          node.k = k;
        }
      }
      cvn["knn_loo"] = tried;
    }
    cvn["L"] = node.L;
    cvn["k"] = node.k;
    // Is the node adaptive? The leave-one-out decisions at the chosen width / k on the training
    // truths: one child for every truth means the rule is static there whatever it measures.
    // Effective neighbours (kernel_q): (Σw)²/Σw² of the held-out weights, mean over truths;
    // close to T-1 means the weights are uniform (the kernel average is the plain mean).
    if ((o.rule == routing::Rule::KernelQ || o.rule == routing::Rule::Knn) && T >= 2) {
      std::vector<int> seen(nd.C, 0);
      double neff = 0;
      std::vector<int> order;
      for (int i = 0; i < T; ++i) {
        int c = 0;
        if (o.rule == routing::Rule::KernelQ) {
          c = kernel_choice(nd, i, node.L);
          double dmin = std::numeric_limits<double>::infinity();
          for (int j = 0; j < T; ++j)
            if (j != i) dmin = std::min(dmin, nd.D[static_cast<size_t>(i) * T + j]);
          double sw = 0, sw2 = 0;
          for (int j = 0; j < T; ++j) {
            if (j == i) continue;
            const double w = std::exp(-(nd.D[static_cast<size_t>(i) * T + j] - dmin) / node.L);
            sw += w;
            sw2 += w * w;
          }
          neff += sw * sw / sw2 / T;
        } else {
          order.clear();
          for (int j = 0; j < T; ++j)
            if (j != i) order.push_back(j);
          std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
            return nd.D[static_cast<size_t>(i) * T + a] < nd.D[static_cast<size_t>(i) * T + b];
          });
          c = knn_choice(nd, i, node.k, order);
          neff += static_cast<double>(std::min(node.k, T - 1)) / T;
        }
        ++seen[c];
      }
      int distinct = 0;
      for (int v : seen) distinct += v > 0;
      const bool largest = o.rule == routing::Rule::KernelQ && o.L == 0 && T >= 3 && node.L >= 1000.0 * std::max(1, nd.d) * (1 - 1e-12);
      cvn["adaptive"] = distinct > 1;
      cvn["loo_children"] = seen;
      cvn["effective_neighbours"] = neff;
      cvn["neighbours_of"] = T - 1;
      if (o.rule == routing::Rule::KernelQ) {
        cvn["width_is_largest"] = largest;
        cvn["uniform"] = largest || neff >= 0.95 * (T - 1);
      }
    }
    cv.push_back(cvn);
    node.train_count = T;
    node.train_x = std::move(nd.x);
    node.train_q = std::move(nd.q);
  }
  json meta = {{"selection", cv}};
  p.meta_json = meta.dump();
  return p;
}

namespace {

// static / oracle: the tree without training data (the group count only keys the test simulation,
// so rules evaluated on one problem share it).
routing::Policy untrained_policy(const std::vector<std::vector<double>>& cands, const Instance& inst, routing::Rule rule,
                                 int groups) {
  routing::Policy p;
  p.rule = rule;
  p.groups = groups;
  p.stage_spacing_m = inst.graph.stage_spacing_m;
  p.sample_spacing_m = inst.auv.sample_spacing_m();
  p.depth_tolerance_m = std::max(0.5, 0.25 * inst.graph.level_spacing_m);
  p.candidates = cands;
  p.nodes = routing::tree_nodes(cands, 0);
  for (auto& n : p.nodes) {
    n.feature_mean.assign(static_cast<size_t>(n.stage) * groups, 0.0);
    n.feature_sd.assign(static_cast<size_t>(n.stage) * groups, 1.0);
  }
  return p;
}

}  // namespace

SolveSummary solve_routing(Problem& prob, const SolveOptions& so, const RoutingTrainOptions& o) {
  auto* rp = dynamic_cast<AdaptiveRoutingProblem*>(&prob);
  if (!rp) return unsupported(prob, so, "routing solvers handle the adaptive_routing problem (a policy), not path problems");
  SolveContext ctx(prob, so);
  if (const std::string why = no_feasible_path(rp->instance()); !why.empty()) return ctx.finish(SolveStatus::Error, why);
  try {
    const RoutingTree tree = build_tree(ctx, *rp, o);
    routing::Policy pol;
    json train_meta = json::object();
    double train_s = 0;
    long long train_pe = 0;
    if (o.rule == routing::Rule::KernelQ || o.rule == routing::Rule::Knn) {
      const auto shared = rp->simulate_cached(tree.candidates, o.groups, TruthStream::Train, o.train_truths, [&](int, int) {
        if (ctx.out_of_budget()) throw OutOfBudget{};
      });
      const RoutingSimulation& sim = *shared;
      pol = train_policy(sim, tree.candidates, rp->instance(), o);
      train_s = sim.seconds;
      train_pe = sim.pe_runs;
      json sel = json::parse(pol.meta_json);
      train_meta = {{"truths", o.train_truths},
                    {"first_truth", sim.stream.first},
                    {"stream", stream_json(sim.stream)},
                    {"seconds", sim.seconds},
                    {"pe_runs", sim.pe_runs},
                    {"backup", "min over continuations (Eq. 7.7)"},
                    {"selection", sel["selection"]}};
      if (sim.jacobians > 0) {
        train_meta["jacobians"] = sim.jacobians;
        train_meta["jacobian_seconds"] = sim.jacobian_seconds;
      }
      // Say it when the width / k choice made the rule static or uniform (issue 26).
      int adaptive = 0, uniform = 0;
      const auto& nodes = train_meta["selection"];
      for (const auto& n : nodes) {
        adaptive += n.value("adaptive", false) ? 1 : 0;
        uniform += n.value("uniform", false) ? 1 : 0;
      }
      std::string note = std::to_string(adaptive) + " of " + std::to_string(nodes.size()) +
                         " decision nodes adaptive (leave-one-out decisions differ between training truths)";
      if (o.rule == routing::Rule::KernelQ)
        note += "; " + std::to_string(uniform) + " with uniform kernel weights (largest width or effective neighbours >= 95 % of all)";
      if (adaptive == 0) note += ": the policy is STATIC (it picks the same child whatever it measures)";
      train_meta["adaptivity"] = {{"nodes", nodes.size()}, {"adaptive_nodes", adaptive}, {"uniform_nodes", uniform}, {"note", note}};
    } else {
      pol = untrained_policy(tree.candidates, rp->instance(), o.rule, o.groups);
    }
    const Instance& inst = rp->instance();
    json terminal = {{"kind", rp->terminal_cost_kind()}, {"what", rp->terminal_cost_what()}, {"unit", rp->unit()}};
    if (rp->sim_options().terminal_cost == TerminalCost::McTl) terminal["realizations"] = rp->sim_options().realizations;
    else terminal["jacobian"] = "tangent PE at c(+), TLr, uncached";
    terminal["seed"] = rp->sim_options().seed;
    // Which stream produced what: training / validation read `seed`, the reported figures the test
    // stream (key test_key); no choice above read it.
    json streams = {{"seeding", to_string(rp->sim_options().seeding)},
                    {"train", stream_json(rp->stream_info(TruthStream::Train))},
                    {"validation", stream_json(rp->stream_info(TruthStream::Validation))},
                    {"test", stream_json(rp->stream_info(TruthStream::Test))}};
    json meta = {{"areabench", {{"version", kVersion}, {"commit", build_commit()}}},
                 {"streams", streams},
                 {"instance", {{"name", inst.name}, {"content_hash", inst.content_hash}, {"file", inst.file}}},
                 {"base_path", tree.base_source},
                 {"terminal_cost", terminal},
                 {"training", train_meta},
                 {"kernel", "f(d) = exp(-d^2/L), weights normalised to sum 1; h relative to the reference child's mean training Q"}};
    if (!tree.base_selection_json.empty()) meta["base_selection"] = json::parse(tree.base_selection_json);
    if (o.rule == routing::Rule::Replan || o.rule == routing::Rule::Rollout) {
      meta["planning"] = {{"realizations", o.plan_realizations},
                          {"planner", o.rule == routing::Rule::Replan
                                          ? "certainty-equivalent re-planning over the candidate tree at every decision node"
                                          : "rollout of the base continuation, posterior-predictive completions"},
                          {"stream", "plan (key = seed)"},
                          {"prior", o.plan_prior}};
      if (o.rule == routing::Rule::Rollout) meta["planning"]["completions"] = o.completions;
      if (o.rule == routing::Rule::Replan && o.replan_completions > 0) {
        meta["planning"]["completions"] = o.replan_completions;
        meta["planning"]["planner"] = "re-planning over the candidate tree at every decision node, each candidate's cost averaged "
                                      "over posterior-predictive completions of its future data";
      }
    }
    pol.meta_json = meta.dump();
    Solution s;
    s.policy_json = routing::policy_to_json(pol);
    const double v = prob.objective().evaluate(s);
    // The test outcome (the problem's own evaluation, cached) travels with the policy for reports.
    {
      const routing::Policy back = routing::parse_policy(s.policy_json, "(policy)");
      const RoutingEvaluation e = rp->evaluate_policy(back);
      const RoutingSimulation& ts = rp->test_simulation(back);
      meta["evaluation"] = {{"test_truths", ts.truth_ids},
                            {"regime", ts.regime},
                            {"chosen", e.chosen},
                            {"oracle_chosen", e.oracle_chosen},
                            {"policy_cost", e.policy_cost},
                            {"base_cost", e.base_cost},
                            {"oracle_cost", e.oracle_cost},
                            {"unit", rp->unit()}};
      if (o.plan_prior == "mixture") meta["evaluation"]["regime_weights"] = rp->plan_regime_weights(back);
      pol.meta_json = meta.dump();
      s.policy_json = routing::policy_to_json(pol);
    }
    ctx.offer(s, v);
    SolveSummary out = ctx.finish(SolveStatus::Feasible);
    out.stats["candidates"] = static_cast<double>(tree.candidates.size());
    out.stats["decision_nodes"] = static_cast<double>(pol.nodes.size());
    out.stats["train_truths"] = (o.rule == routing::Rule::KernelQ || o.rule == routing::Rule::Knn) ? o.train_truths : 0;
    out.stats["train_s"] = train_s;
    out.stats["train_pe_runs"] = static_cast<double>(train_pe);
    if (o.rule == routing::Rule::Replan || o.rule == routing::Rule::Rollout) {
      out.stats["plan_pe_runs"] = static_cast<double>(rp->planning_pe_runs());
      out.stats["plan_s"] = rp->planning_seconds();
    }
    return out;
  } catch (const OutOfBudget&) {
    return ctx.finish(SolveStatus::Timeout, "budget ran out during the base-path validation or the training simulation");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    return ctx.finish(SolveStatus::Error, e.what());
  }
}

namespace {

class RouteSolver final : public Solver {
 public:
  RouteSolver(std::string name, RoutingTrainOptions o) : name_(std::move(name)), o_(std::move(o)) {}
  std::string name() const override { return name_; }
  bool supports(const Problem& p) const override { return dynamic_cast<const AdaptiveRoutingProblem*>(&p) != nullptr; }
  SolveSummary solve(Problem& p, const SolveOptions& so) override { return solve_routing(p, so, o_); }

 private:
  std::string name_;
  RoutingTrainOptions o_;
};

}  // namespace

SolverInfo routing_solver_info(const std::string& name, const std::string& summary, routing::Rule rule) {
  return {name, summary, {DecisionSpace::Policy}, routing_param_specs(rule),
          [name, rule](const Params& p) -> std::unique_ptr<Solver> {
            return std::make_unique<RouteSolver>(name, routing_options(rule, p));
          }};
}

}  // namespace areabench::solvers
