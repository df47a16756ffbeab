// The linearised-TL objective (dense cross-check, incremental = full), the linear_tl_path problem
// with path solvers, the Monte-Carlo machinery (prior sampler, Matheron posterior realizations).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "areabench/graph.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/registry.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/mc_tl.hpp"
#include "helpers.hpp"

namespace areabench::tl {
namespace {

double dense_reduction(const LinearTlObjective& obj, const std::vector<double>& z) {
  const auto& M = obj.model();
  const oa::DataSet d = oa::project_path(obj.instance(), M.grid(), z);
  const Eigen::MatrixXd& A = obj.jacobian().A;
  const Eigen::VectorXd& w = obj.setup().grid.weights;
  return (w.asDiagonal() * A * M.ur(d) * A.transpose()).trace();
}

TEST(LinearTl, EqualsDenseTraceAndIncremental) {
  for (const char* name : {"fig7-10.json", "small.json", "mb06-b5.json"}) {
    SCOPED_TRACE(name);
    const Instance inst = test::bundled(name);
    LinearTlObjective obj(inst, JacobianOptions{});
    const std::vector<double> z = test::zigzag(inst);
    Solution s;
    s.depths_m = z;
    const double v = obj.evaluate(s);
    const double dense = dense_reduction(obj, z);
    EXPECT_GT(v, 0.0);
    EXPECT_NEAR(v, dense, 1e-9 * dense);
    // Incremental: push the segments in order.
    auto inc = obj.incremental();
    ASSERT_NE(inc, nullptr);
    const double dr = inst.graph.stage_spacing_m;
    double sum = 0;
    for (size_t k = 0; k + 1 < z.size(); ++k) sum += inc->push(k * dr, z[k], (k + 1) * dr, z[k + 1]);
    EXPECT_NEAR(inc->value(), v, 1e-9 * v);
    EXPECT_NEAR(sum, v, 1e-9 * v);
    inc->pop();
    inc->push((z.size() - 2) * dr, z[z.size() - 2], (z.size() - 1) * dr, z.back());
    EXPECT_NEAR(inc->value(), v, 1e-9 * v);
    // Details: prior >= posterior, reduction within the prior.
    const auto det = obj.details(s);
    ASSERT_EQ(det.size(), 5u);  // reduction, prior, posterior, percent, unresolved
    EXPECT_EQ(det[0].name, "linear_tl.reduction");
    EXPECT_DOUBLE_EQ(det[0].value, v);
    EXPECT_EQ(det[0].unit, "dB^2*m^2");
    auto fig = [&](const std::string& n) {
      for (const auto& x : det)
        if (x.name == n) return x.value;
      ADD_FAILURE() << "no figure " << n;
      return 0.0;
    };
    const double prior = fig("linear_tl.prior_total"), post = fig("linear_tl.posterior_total");
    EXPECT_LT(v, prior);
    EXPECT_NEAR(post, prior - v + inst.svp.unresolved_variance * obj.weight_factor().squaredNorm(), 1e-9 * prior);
    // prior total = tr(W A Λ(-) Aᵀ) densely, and = Σ w·(prior map).
    const Eigen::MatrixXd& A = obj.jacobian().A;
    const Eigen::VectorXd& w = obj.setup().grid.weights;
    EXPECT_NEAR(prior, (w.asDiagonal() * A * prior_covariance(obj.model()) * A.transpose()).trace(), 1e-9 * prior);
    EXPECT_NEAR(prior, w.dot(obj.prior_variance_map()), 1e-9 * prior);
    EXPECT_NEAR(post, w.dot(obj.posterior_variance_map(z)), 1e-9 * prior);
  }
}

// Every path solver works on linear_tl_path: exhaustive = brute force over all 139 paths of the
// Fig. 7-10 graph, full look-back (n = N) = exhaustive.
TEST(LinearTlPath, ExhaustiveAndLookbackFindTheBruteForceOptimum) {
  const Instance inst = test::bundled("fig7-10.json");
  auto prob = make_problem("linear_tl_path", inst);
  auto* pp = dynamic_cast<PathProblem*>(prob.get());
  ASSERT_NE(pp, nullptr);
  const PathGraph& g = pp->graph();
  // Brute force by depth-first enumeration.
  double best = -1;
  int count = 0;
  std::vector<int> stack{g.start()};
  std::function<void(int)> dfs = [&](int node) {
    for (int nx : g.successors(node)) {
      if (nx == g.end()) {
        Solution s;
        s.depths_m = g.depths_of(stack);
        best = std::max(best, prob->objective().evaluate(s));
        ++count;
        continue;
      }
      stack.push_back(nx);
      dfs(nx);
      stack.pop_back();
    }
  };
  dfs(g.start());
  ASSERT_EQ(count, 139);
  for (const char* spec : {"exhaustive", "lookback:n=4"}) {
    SCOPED_TRACE(spec);
    auto solver = make_solver(spec);
    ASSERT_TRUE(solver->supports(*prob));
    const SolveSummary r = solver->solve(*prob, SolveOptions{});
    ASSERT_EQ(r.status, SolveStatus::Optimal) << r.message;
    EXPECT_NEAR(prob->objective().evaluate(r.solution), best, 1e-9 * best);
  }
  // report(): linear TL first, then the SVP-variance figures.
  Solution s;
  s.depths_m = test::zigzag(inst);
  const auto rep = prob->report(s);
  ASSERT_GE(rep.size(), 8u);
  EXPECT_EQ(rep[0].name, "linear_tl.reduction");
  bool has_svp = false;
  for (const auto& v : rep) has_svp |= v.name == "svp_variance.reduction";
  EXPECT_TRUE(has_svp);
  for (const auto& v : rep) EXPECT_NE(v.name, "mc_tl.posterior");  // MC only on request
  // mc=true: report() adds the Monte-Carlo value, which the same seed reproduces.
  auto mcp = make_problem("linear_tl_path:mc=true,mc_truths=2,mc_realizations=4,mc_seeding=legacy", inst);
  const auto rep_mc = mcp->report(s);
  McOptions mo;
  mo.truths = 2;
  mo.realizations = 4;
  const double direct = MonteCarloTl(inst, mo).posterior(s.depths_m).value;
  bool has_mc = false;
  for (const auto& v : rep_mc)
    if (v.name == "mc_tl.posterior") {
      has_mc = true;
      EXPECT_DOUBLE_EQ(v.value, direct);
    }
  EXPECT_TRUE(has_mc);
  EXPECT_THROW(make_problem("linear_tl_path:field=tlx", inst), std::invalid_argument);
}

// The Kronecker prior sampler reproduces ρ between SVP points and OA nodes (Eq. 5.16).
TEST(MonteCarlo, PriorSamplerCovarianceMatchesTheModel) {
  const Instance inst = test::bundled("small.json");
  const oa::OaModel M(inst);
  const PriorSampler S(M);
  std::mt19937_64 rng(7);
  const int svp_a = 0, svp_b = 5;  // r = 0: z = 0 and z = 25 m (several Lz apart: ρ ≈ 0)
  int svp_c = -1;                  // next range (500 m) at the same depth as svp_a
  for (int i = 0; i < M.size(); ++i)
    if (std::abs(M.svp_range(i) - 500) < 1e-9 && M.svp_depth(i) == M.svp_depth(svp_a)) svp_c = i;
  ASSERT_GE(svp_c, 0);
  const int node = M.grid().nearest(250, 2.0 * M.grid().dz());
  const int N = 20000;
  double saa = 0, sac = 0, sab = 0, san = 0, snn = 0;
  Eigen::MatrixXd X;
  for (int k = 0; k < N; ++k) {
    S.sample(rng, X);
    const double a = S.svp(X, svp_a), b = S.svp(X, svp_b), c = S.svp(X, svp_c), nv = S.node(X, node);
    saa += a * a, sab += a * b, sac += a * c, san += a * nv, snn += nv * nv;
  }
  const Eigen::MatrixXd G = M.cross_cov({{node, 1.0}});
  const Eigen::MatrixXd C = prior_covariance(M);
  const double tol = 4.0 / std::sqrt(N);  // a few sampling standard errors (relative)
  auto near = [&](double est, double exact, double scale) { EXPECT_NEAR(est / N, exact, tol * scale); };
  const double sa = M.sigma()[svp_a];
  near(saa, C(svp_a, svp_a), sa * sa);
  near(sab, C(svp_a, svp_b), sa * M.sigma()[svp_b]);
  near(sac, C(svp_a, svp_c), sa * M.sigma()[svp_c]);
  near(san, G(svp_a, 0), sa * M.node_sigma(node));
  near(snn, M.node_sigma(node) * M.node_sigma(node), M.node_sigma(node) * M.node_sigma(node));
}

// Matheron's rule: posterior realizations have covariance Λ(-) - UR + Λc2 I (Eq. 5.9) around c(+).
TEST(MonteCarlo, PosteriorRealizationsHaveTheOaPosteriorCovariance) {
  const Instance inst = test::bundled("small.json");
  McOptions o;
  o.truths = 1;
  const MonteCarloTl mc(inst, o);
  const std::vector<double> z = test::zigzag(inst);
  const McPrepared p = mc.prepare(&z, 1, true);
  const oa::OaModel& M = mc.model();
  Eigen::MatrixXd post = prior_covariance(M) - M.ur(p.data);
  post.diagonal().array() += inst.svp.unresolved_variance;
  const int N = 4000, n = M.size();
  Eigen::MatrixXd X;
  Eigen::VectorXd c;
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < N; ++k) {
    mc.realization(p, 0, k, c, X);
    const Eigen::VectorXd e = c - p.cplus[0];
    mean += e;
    cov += e * e.transpose();
  }
  cov /= N;
  mean /= N;
  // Trace (weighted by nothing) and a few diagonal entries, within sampling error.
  EXPECT_NEAR(cov.trace() / post.trace(), 1.0, 0.05);
  const Eigen::VectorXd pd = post.diagonal().cwiseSqrt();
  EXPECT_LT((mean.array() / pd.array()).abs().maxCoeff(), 5.0 / std::sqrt(N) * 3);
  // The posterior is much tighter than the prior at the sampled points.
  EXPECT_LT(post.trace(), prior_covariance(M).trace());
  // Common random numbers: the same seed gives the same realization.
  Eigen::VectorXd c2;
  mc.realization(p, 0, 3, c, X);
  mc.realization(p, 0, 3, c2, X);
  EXPECT_EQ((c - c2).cwiseAbs().maxCoeff(), 0.0);
}

// Same seed -> same value for the same path (deterministic, thread-count independent).
TEST(MonteCarlo, SeededAndThreadIndependent) {
  const Instance inst = test::bundled("fig7-10.json");
  McOptions o;
  o.truths = 2;
  o.realizations = 8;
  o.threads = 1;
  const MonteCarloTl a(inst, o);
  o.threads = 2;
  const MonteCarloTl b(inst, o);
  const std::vector<double> z = test::zigzag(inst);
  const McResult ra = a.posterior(z), rb = b.posterior(z);
  EXPECT_EQ(ra.value, rb.value);
  EXPECT_GT(ra.value, 0.0);
  EXPECT_GT(ra.std_error, 0.0);
  EXPECT_EQ(ra.pe_runs, 16);
  o.seed = 2;
  const MonteCarloTl c(inst, o);
  EXPECT_NE(c.posterior(z).value, ra.value);
}

}  // namespace
}  // namespace areabench::tl

namespace areabench::tl {
namespace {

// The per-thread workspaces (issue 13) change no bit: these values were computed by the code
// before the workspaces (commit "bench_tl: BM_PeRunTl ..."), Release build, g++ 12, x86-64.
// Repeated calls on one object (workspaces warm) and a second object must give them again.
TEST(MonteCarlo, WorkspacesKeepEveryBit) {
  const Instance inst = test::bundled("fig7-10.json");
  const std::vector<double> z = test::zigzag(inst);
  // Values of the code before the workspaces (x86-64, g++ 12, Release, this machine's kernels):
  // compared to 1e-9 relative, since another CPU may pick another dense kernel (AREABENCH_KERNEL)
  // and round differently; every call and thread count must then agree with the first to the bit.
  const double want[] = {0x1.523288468940cp+3, 0x1.f0f083e47075p+0, 0x1.f002b700184fap+2, 0x1.ef67e537004cdp+0,
                         0x1.091b17e1633cep+12};
  std::vector<double> first;
  for (int threads : {1, 2}) {
    McOptions o;
    o.truths = 2;
    o.realizations = 6;
    o.threads = threads;
    const MonteCarloTl mc(inst, o);
    const McPrepared prep = mc.prepare(&z, 1, o.unresolved);
    for (int rep = 0; rep < 2; ++rep) {
      const McResult r = mc.posterior(z);
      const McTruthResult g = mc.posterior_given_data(prep.data, prep.data_values[0], 5, 77);
      const std::vector<double> got{r.value, r.std_error, g.value, g.std_error, mc.prior(3, Field::Tl).value};
      if (first.empty()) {
        first = got;
        for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-9 * std::abs(want[i])) << i;
      }
      for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], first[i]) << "threads " << threads << ", call " << rep << ", " << i;
    }
  }
}

// Seed streams of the mc_tl objective (issue 26): evaluate() (what an optimiser compares) reads
// the validation stream of `seed`, details() (the reported figure) the test stream of test_key.
// Two paths (a zigzag, a level path): the one picked by evaluate() and every evaluate() value are the same whatever
// test_key; the reported figures differ. legacy: one stream, the engine on `seed` itself.
TEST(MonteCarlo, ObjectiveChoosesOnValidationAndReportsOnTheTestStream) {
  const Instance inst = test::bundled("fig7-10.json");
  const PathGraph g(inst);
  std::vector<std::vector<double>> paths{test::zigzag(inst), std::vector<double>(g.stages() + 1, g.start_depth())};
  auto pick = [&](Objective& o, std::vector<double>& values) {
    int best = 0;
    for (size_t i = 0; i < paths.size(); ++i) {
      Solution s;
      s.depths_m = paths[i];
      values.push_back(o.evaluate(s));
      if (values.back() < values[best]) best = static_cast<int>(i);
    }
    return best;
  };
  auto a = make_objective("mc_tl:truths=2,realizations=4,threads=1,test_key=1", inst);
  auto b = make_objective("mc_tl:truths=2,realizations=4,threads=1,test_key=2", inst);
  std::vector<double> va, vb;
  const int ca = pick(*a, va), cb = pick(*b, vb);
  EXPECT_EQ(ca, cb);
  EXPECT_EQ(va, vb);
  Solution chosen;
  chosen.depths_m = paths[ca];
  const auto da = a->details(chosen), db = b->details(chosen);
  ASSERT_EQ(da[0].name, "mc_tl.posterior");
  EXPECT_GT(da[0].value, 0.0);
  EXPECT_NE(da[0].value, db[0].value);
  EXPECT_NE(da[0].value, va[ca]);  // the figure is not the one the choice saw
  McOptions o;
  o.truths = 2;
  o.realizations = 4;
  o.threads = 1;
  o.seed = stream_seed("test", 1);
  EXPECT_EQ(da[0].value, MonteCarloTl(inst, o).posterior(paths[ca]).value);
  // test_truths sizes the reported figure only.
  auto c = make_objective("mc_tl:truths=2,realizations=4,threads=1,test_truths=3", inst);
  EXPECT_EQ(c->evaluate(chosen), va[ca]);
  EXPECT_EQ(c->details(chosen)[2].value, 12.0);  // pe_runs = 3 test truths x 4 realizations
  auto legacy = make_objective("mc_tl:truths=2,realizations=4,threads=1,seeding=legacy,test_key=5", inst);
  o.seed = 1;
  const double direct = MonteCarloTl(inst, o).posterior(paths[ca]).value;
  EXPECT_EQ(legacy->evaluate(chosen), direct);
  EXPECT_EQ(legacy->details(chosen)[0].value, direct);
}

}  // namespace
}  // namespace areabench::tl
