// Benchmarks of the yoyo_params problem (thesis Ch. 7.2, 9.4).
//   BM_LinearGrid4x4   the 4 x 4 grid, linear evaluator, 100 truths, 2 threads (target <= 30 s)
//   BM_Fly             vehicle simulator throughput (CTD samples per second)
//   --study [--mc] [--truths N] [--mc_truths T] [--realizations R] [--threads K] [--bootstrap B]
//           [--instance FILE]... [--json FILE]
//       f(p, gamma) ± SE over the instance's grid plus gamma = inf (the non-adaptive yoyo) for the
//       linear and svp evaluators (N = 100 truths) and, with --mc, the Monte-Carlo evaluator
//       (T = 50 truths x R = 20 realizations) and the linear one on the same T truths; the optima
//       beside the thesis's (Fig. 9-18/9-19); paired differences (best vs empirical, gamma = inf vs
//       best) with their SE; the Spearman rank correlation of linear and MC over the grid with its
//       SE by the paired bootstrap over truths (B = 2000) and by Bonett-Wright; --json writes it all
//       (per-truth values included), atomically, after each instance. Progress on stderr.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "areabench/fileio.hpp"
#include "areabench/problems/yoyo_params.hpp"
#include "areabench/registry.hpp"
#include "areabench/sim/track.hpp"
#include "areabench/sim/truth.hpp"
#include "areabench/sim/vehicle.hpp"
#include "areabench/stats.hpp"
#include "areabench/tl/linear_tl.hpp"

namespace {

using namespace areabench;

std::string instance_file(const std::string& name) { return std::string(AREABENCH_INSTANCES) + "/" + name; }

void BM_LinearGrid4x4(benchmark::State& state) {
  const Instance inst = load_instance(instance_file("mb06-b5.json"));
  for (auto _ : state) {
    auto problem = make_problem("yoyo_params:evaluator=linear,truths=100,threads=2", inst);
    const SolveSummary s = make_solver("grid")->solve(*problem, SolveOptions{});
    state.counters["p"] = s.solution.params.empty() ? 0 : s.solution.params[0];
    state.counters["gamma"] = s.solution.params.empty() ? 0 : s.solution.params[1];
    state.counters["evaluations"] = static_cast<double>(s.evaluations);
  }
}
BENCHMARK(BM_LinearGrid4x4)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

void BM_Fly(benchmark::State& state) {
  const Instance inst = load_instance(instance_file("mb06-b5.json"));
  const oa::OaModel model(inst);
  const sim::TruthSet truths(model, sim::TruthOptions{});
  long long samples = 0;
  int t = 0;
  for (auto _ : state) {
    sim::YoyoController ctl(20, 0.5);
    const sim::Track tr = sim::fly(inst, ctl, truths, t++ % 8);
    samples += static_cast<long long>(tr.samples.size());
  }
  state.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Fly)->Unit(benchmark::kMillisecond);

// ---- the study (--study): f over the grid, per truth, for several evaluators on common truths ----

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// One evaluator over the instance's grid (K = |grid_p| x |grid_gamma| points, p slowest) and, as
// point K, the non-adaptive yoyo gamma = inf (p = the empirical p; p does not matter there).
struct Grid {
  std::string spec, unit, evaluator;
  int truths = 0, realizations = 0;
  std::vector<double> ps, gs, f, se;
  std::vector<std::vector<double>> per_truth;  // [point][truth]
  double wall_s = 0, cpu_s = 0;
  long long pe_runs_charged = 0;
  LruCacheStats score_memo, truth_memo;
  int best = 0;  // argmin over the K grid points (gamma = inf excluded)
  int grid_size() const { return static_cast<int>(ps.size()) - 1; }
  int index(double p, double g) const {
    for (size_t k = 0; k < ps.size(); ++k)
      if (ps[k] == p && gs[k] == g) return static_cast<int>(k);
    return -1;
  }
  std::vector<std::vector<double>> grid_per_truth() const {
    return {per_truth.begin(), per_truth.begin() + grid_size()};
  }
  std::vector<double> grid_f() const { return {f.begin(), f.begin() + grid_size()}; }
};

Grid run_grid(const Instance& inst, const std::string& spec) {
  Grid g;
  g.spec = spec;
  const double w0 = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  const double c0 = cpu_seconds();
  auto problem = make_problem(spec, inst);
  const auto& yp = dynamic_cast<const YoyoParamsProblem&>(*problem).yoyo_objective();
  g.unit = yp.unit();
  g.evaluator = yoyo::to_string(yp.options().evaluator);
  g.truths = yp.options().truths;
  g.realizations = yp.options().realizations;
  std::vector<std::pair<double, double>> pts;
  for (int p : inst.yoyo.grid_p)
    for (double gm : inst.yoyo.grid_gamma_per_s) pts.emplace_back(p, gm);
  pts.emplace_back(inst.yoyo.empirical_p, HUGE_VAL);
  for (const auto& [p, gm] : pts) {
    const double t0 = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    const yoyo::YoyoScore r = yp.score(static_cast<int>(p), gm);
    g.ps.push_back(p);
    g.gs.push_back(gm);
    g.f.push_back(r.value);
    g.se.push_back(r.std_error);
    g.pe_runs_charged += r.pe_runs;
    std::vector<double> v;
    for (const auto& t : r.per_truth) v.push_back(t.posterior);
    g.per_truth.push_back(std::move(v));
    const double t1 = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    std::fprintf(stderr, "[%s %s] p=%g gamma=%g: %.6g ± %.3g (%.1f s)\n", inst.name.c_str(), g.evaluator.c_str(), p, gm,
                 r.value, r.std_error, t1 - t0);
  }
  g.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count() - w0;
  g.cpu_s = cpu_seconds() - c0;
  g.score_memo = yp.score_memo_stats();
  g.truth_memo = yp.truth_memo_stats();
  for (int k = 1; k < g.grid_size(); ++k)
    if (g.f[k] < g.f[g.best]) g.best = k;
  std::printf("\n%s on %s: %d truths%s, %.1f s wall, %.1f s CPU, %s\n       ", spec.c_str(), inst.name.c_str(), g.truths,
              g.evaluator == "mc" ? (" x " + std::to_string(g.realizations) + " realizations").c_str() : "", g.wall_s, g.cpu_s,
              g.unit.c_str());
  for (double gm : inst.yoyo.grid_gamma_per_s) std::printf("   gamma=%-14g", gm);
  std::printf("\n");
  int k = 0;
  for (int p : inst.yoyo.grid_p) {
    std::printf("p=%-4d", p);
    for (size_t j = 0; j < inst.yoyo.grid_gamma_per_s.size(); ++j, ++k)
      std::printf("  %10.5g ± %-7.2g%s", g.f[k], g.se[k], k == g.best ? "*" : " ");
    std::printf("\n");
  }
  const int K = g.grid_size();
  std::printf("gamma=inf (non-adaptive UB-LB yoyo): %.6g ± %.2g\n", g.f[K], g.se[K]);
  std::printf("optimum of the grid p=%g gamma=%g: %.6g ± %.2g\n", g.ps[g.best], g.gs[g.best], g.f[g.best], g.se[g.best]);
  if (g.evaluator == "mc") std::printf("PE runs charged %lld (before the memo of coinciding tracks)\n", g.pe_runs_charged);
  std::fflush(stdout);
  return g;
}

void print_paired(const char* what, const Grid& g, int a, int b) {
  const PairedDifference d = paired_difference(g.per_truth[a], g.per_truth[b]);
  std::printf("  %-6s %-44s %+.5g ± %.2g %s (%.1f SE)\n", g.evaluator.c_str(), what, d.mean, d.std_error, g.unit.c_str(),
              d.std_error > 0 ? d.mean / d.std_error : 0.0);
}

void paired_report(const Instance& inst, const Grid& g) {
  const int K = g.grid_size(), emp = g.index(inst.yoyo.empirical_p, inst.yoyo.empirical_gamma_per_s);
  char buf[128];
  if (emp >= 0 && emp != g.best) {
    std::snprintf(buf, sizeof buf, "f(%g, %g) - f(empirical %g, %g):", g.ps[g.best], g.gs[g.best], g.ps[emp], g.gs[emp]);
    print_paired(buf, g, g.best, emp);
  }
  std::snprintf(buf, sizeof buf, "f(gamma=inf) - f(grid optimum %g, %g):", g.ps[g.best], g.gs[g.best]);
  print_paired(buf, g, K, g.best);
  if (emp >= 0) {
    std::snprintf(buf, sizeof buf, "f(gamma=inf) - f(empirical %g, %g):", g.ps[emp], g.gs[emp]);
    print_paired(buf, g, K, emp);
  }
}

nlohmann::json grid_json(const Grid& g) {
  nlohmann::json j;
  j["spec"] = g.spec;
  j["evaluator"] = g.evaluator;
  j["unit"] = g.unit;
  j["truths"] = g.truths;
  if (g.evaluator == "mc") j["realizations"] = g.realizations;
  j["wall_s"] = g.wall_s;
  j["cpu_s"] = g.cpu_s;
  j["best"] = {{"p", g.ps[g.best]}, {"gamma", g.gs[g.best]}};
  j["memo"] = {{"score_entries", g.score_memo.entries}, {"truth_entries", g.truth_memo.entries},
               {"truth_hits", g.truth_memo.hits}, {"truth_bytes", g.truth_memo.bytes}};
  for (size_t k = 0; k < g.ps.size(); ++k) {
    nlohmann::json pt = {{"p", g.ps[k]}, {"f", g.f[k]}, {"se", g.se[k]}, {"per_truth", g.per_truth[k]}};
    pt["gamma"] = std::isfinite(g.gs[k]) ? nlohmann::json(g.gs[k]) : nlohmann::json("inf");
    j["points"].push_back(pt);
  }
  return j;
}

void write_json_atomic(const std::string& path, const nlohmann::json& j) {
  areabench::write_file_atomic(path, j.dump(1) + "\n", "--json");  // the output-path policy of fileio.hpp
}

struct StudyArgs {
  bool mc = false;
  int truths = 100, mc_truths = 50, realizations = 20, threads = 2, bootstrap = 2000;
  std::vector<std::string> files;
  std::string json;
};

int usage(const std::string& bad) {
  std::fprintf(stderr,
               "bench_yoyo --study: unknown or incomplete option '%s'\n"
               "usage: bench_yoyo --study [--mc] [--truths N] [--mc_truths T] [--realizations R] [--threads K]\n"
               "                  [--bootstrap B] [--instance FILE]... [--json FILE]\n",
               bad.c_str());
  return 2;
}

int study(int argc, char** argv) {
  StudyArgs a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto num = [&](int& v) {
      if (i + 1 >= argc) return false;
      char* end = nullptr;
      const long x = std::strtol(argv[++i], &end, 10);
      if (*end || x < 1 || x > 1000000) return false;
      v = static_cast<int>(x);
      return true;
    };
    if (s == "--study") continue;
    if (s == "--mc") a.mc = true;
    else if (s == "--truths") { if (!num(a.truths)) return usage(s); }
    else if (s == "--mc_truths") { if (!num(a.mc_truths)) return usage(s); }
    else if (s == "--realizations") { if (!num(a.realizations)) return usage(s); }
    else if (s == "--threads") { if (!num(a.threads)) return usage(s); }
    else if (s == "--bootstrap") { if (!num(a.bootstrap)) return usage(s); }
    else if (s == "--instance" && i + 1 < argc) a.files.push_back(argv[++i]);
    else if (s == "--json" && i + 1 < argc) a.json = argv[++i];
    else return usage(s);
  }
  if (a.mc && (a.mc_truths < 2 || a.realizations < 2)) return usage("--mc_truths / --realizations below 2");
  if (a.files.empty()) a.files = {instance_file("mb06-b5.json"), instance_file("mb06-b5-lr400.json")};
  struct Thesis {
    const char* name;
    double mc_p, mc_g, lin_p, lin_g;
  };
  const Thesis thesis[] = {{"mb06-b5", 40, 0.5, 20, 0.9}, {"mb06-b5-lr400", 10, 0.5, 40, 0.5}};
  const std::string th = ",threads=" + std::to_string(a.threads);
  nlohmann::json out;
  out["command"] = "bench_yoyo --study";
  for (int i = 1; i < argc; ++i) out["args"].push_back(argv[i]);
  for (const auto& f : a.files) {
    const Instance inst = load_instance(f);
    nlohmann::json ji;
    ji["instance"] = inst.name;
    const Grid lin = run_grid(inst, "yoyo_params:evaluator=linear" + th + ",truths=" + std::to_string(a.truths));
    const Grid svp = run_grid(inst, "yoyo_params:evaluator=svp" + th + ",truths=" + std::to_string(a.truths));
    std::printf("\nSpearman(linear, svp) over the %d grid points = %.3f\n", lin.grid_size(),
                spearman_rank_correlation(lin.grid_f(), svp.grid_f()));
    for (const auto& t : thesis)
      if (inst.name == t.name)
        std::printf("thesis optima on %s: MC (%g, %g), linear (%g, %g); empirical (20, 0.5)\n", t.name, t.mc_p, t.mc_g, t.lin_p,
                    t.lin_g);
    std::printf("paired differences over the same truths (common random numbers):\n");
    paired_report(inst, lin);
    paired_report(inst, svp);
    ji["linear"] = grid_json(lin);
    ji["svp"] = grid_json(svp);
    if (a.mc) {
      const Grid m = run_grid(inst, "yoyo_params:evaluator=mc" + th + ",truths=" + std::to_string(a.mc_truths) +
                                        ",realizations=" + std::to_string(a.realizations));
      // The linear evaluator on the MC's truths (same seed: truths 0..T-1 are the same oceans
      // with the same noise), so that the bootstrap can resample truths in pairs.
      const bool same_truths = a.mc_truths == a.truths;
      const Grid lt = same_truths
                          ? lin
                          : run_grid(inst, "yoyo_params:evaluator=linear" + th + ",truths=" + std::to_string(a.mc_truths));
      const auto boot = spearman_bootstrap_over_truths(lt.grid_per_truth(), m.grid_per_truth(), a.bootstrap, 20070601);
      const auto bw = spearman_bonett_wright(boot.rho, m.grid_size());
      std::printf("\nSpearman(linear, mc) over the %d grid points, both on the same %d truths: %.3f\n", m.grid_size(),
                  a.mc_truths, boot.rho);
      std::printf("  bootstrap over truths (%d replicates, paired): SE %.3f, 95%% interval [%.3f, %.3f]\n", a.bootstrap,
                  boot.std_error, boot.lo, boot.hi);
      std::printf("  Bonett-Wright (16 points as a sample of pairs): SE %.3f, 95%% interval [%.3f, %.3f]\n", bw.std_error,
                  bw.lo, bw.hi);
      std::printf("Spearman(linear %d truths, mc) = %.3f; Spearman(svp, mc) = %.3f\n", a.truths,
                  spearman_rank_correlation(lin.grid_f(), m.grid_f()), spearman_rank_correlation(svp.grid_f(), m.grid_f()));
      const auto fm = bootstrap_argmin_frequency(m.grid_per_truth(), a.bootstrap, 20070602);
      const auto fl = bootstrap_argmin_frequency(lt.grid_per_truth(), a.bootstrap, 20070603);
      std::printf("bootstrap frequency of being the grid optimum (linear %d truths / mc):\n", a.mc_truths);
      for (int k = 0; k < m.grid_size(); ++k)
        if (fm[k] >= 0.01 || fl[k] >= 0.01) std::printf("  p=%g gamma=%g: %.2f / %.2f\n", m.ps[k], m.gs[k], fl[k], fm[k]);
      std::printf("linear optimum (%d truths) under MC: %.6g ± %.2g (MC optimum %.6g ± %.2g)\n", a.mc_truths, m.f[lt.best],
                  m.se[lt.best], m.f[m.best], m.se[m.best]);
      std::printf("paired differences over the same truths (common random numbers):\n");
      paired_report(inst, m);
      if (!same_truths) paired_report(inst, lt);
      ji["mc"] = grid_json(m);
      if (!same_truths) ji["linear_on_mc_truths"] = grid_json(lt);
      ji["spearman_linear_mc"] = {{"rho", boot.rho},
                                  {"bootstrap_se", boot.std_error},
                                  {"bootstrap_95", {boot.lo, boot.hi}},
                                  {"bootstrap_replicates", a.bootstrap},
                                  {"bonett_wright_se", bw.std_error},
                                  {"bonett_wright_95", {bw.lo, bw.hi}}};
      ji["argmin_frequency"] = {{"linear", fl}, {"mc", fm}};
    }
    out["instances"].push_back(ji);
    if (!a.json.empty()) write_json_atomic(a.json, out);  // after every instance: a long run keeps what it has
  }
  return 0;
}

// ---- --physics: why the non-adaptive yoyo (gamma = inf) wins or loses on an instance ----
// For a few controllers over T truths: where the samples go relative to the prior's sigma peak,
// where the adaptive turns are, and the split of the SVP and linearised TLr variance reductions
// over three bands of SVP points (sigma >= half the maximum: the "thermocline" band; above it;
// below it), with the same split of the prior. M = Bᵀ B (B = W^½ A), so the TLr reduction
// tr(B UR Bᵀ) = Σ_ij M_ij UR_ij splits into band blocks plus cross terms between bands.
int physics(int argc, char** argv) {
  std::string file = instance_file("mb06-b5.json");
  int T = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--physics") continue;
    if (s == "--instance" && i + 1 < argc) file = argv[++i];
    else if (s == "--truths" && i + 1 < argc) T = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: bench_yoyo --physics [--instance FILE] [--truths T]\n");
      return 2;
    }
  }
  const Instance inst = load_instance(file);
  const tl::LinearTlObjective lin(inst, tl::JacobianOptions{});
  const oa::OaModel& model = lin.model();
  const oa::OaGrid& grid = model.grid();
  const Eigen::MatrixXd& B = lin.weight_factor();
  const Eigen::MatrixXd M = B.transpose() * B;
  const Eigen::MatrixXd P = tl::prior_covariance(model);
  const int n = model.size();
  const double smax = model.sigma().maxCoeff();
  // Depth of the sigma peak per SVP range column, and each SVP point's band.
  std::map<double, std::pair<double, double>> peak;  // range -> (sigma, depth)
  for (int i = 0; i < n; ++i) {
    auto& pk = peak[model.svp_range(i)];
    if (model.sigma()[i] > pk.first) pk = {model.sigma()[i], model.svp_depth(i)};
  }
  auto peak_depth = [&](double r) {  // sigma-peak depth of the SVP column nearest to r
    double best = HUGE_VAL, z = 0;
    for (const auto& [rr, pk] : peak)
      if (std::abs(rr - r) < best) best = std::abs(rr - r), z = pk.second;
    return z;
  };
  const char* band_name[3] = {"above (mixed layer)", "thermocline (sigma >= max/2)", "below (deep layer)"};
  std::vector<int> band(n);
  for (int i = 0; i < n; ++i)
    band[i] = model.sigma()[i] >= smax / 2 ? 1 : (model.svp_depth(i) < peak[model.svp_range(i)].second ? 0 : 2);
  auto split = [&](const Eigen::MatrixXd& X, double out[4]) {  // band blocks of Σ M∘X, then cross terms
    for (int b = 0; b < 4; ++b) out[b] = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) out[band[i] == band[j] ? band[i] : 3] += M(i, j) * X(i, j);
  };
  const double reach = inst.auv.depth_max_m;
  std::printf("%s: %d SVP points, sigma max %.3g m/s; LB %.0f m, seabed %.0f-%.0f m; Rw %.3g (m/s)^2\n", inst.name.c_str(),
              n, smax, reach, inst.section.seabed_depth(0), inst.section.seabed_depth(inst.section.max_range_m),
              inst.svp.noise_variance);
  double pr[4];
  split(P, pr);
  double cnt[3] = {0, 0, 0}, svp_prior[3] = {0, 0, 0}, unreach[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    ++cnt[band[i]];
    svp_prior[band[i]] += model.weights()[i] * model.sigma()[i] * model.sigma()[i];
    if (model.svp_depth(i) > reach) unreach[band[i]] += model.weights()[i] * model.sigma()[i] * model.sigma()[i];
  }
  std::printf("\nprior by band: SVP points, SVP variance Σ w σ² ((m/s)^2*m^2; of it below LB), TLr variance block "
              "(%s)\n", lin.unit().c_str());
  for (int b = 0; b < 3; ++b)
    std::printf("  %-30s %4.0f  %10.5g (%9.4g)  %10.5g (%4.1f %%)\n", band_name[b], cnt[b], svp_prior[b], unreach[b], pr[b],
                100 * pr[b] / lin.prior_total());
  std::printf("  %-30s       %10s              %10.5g (%4.1f %%)   total %.6g\n", "cross terms between bands", "", pr[3],
              100 * pr[3] / lin.prior_total(), lin.prior_total());
  // The mean |dc/dz| of the prior c̄ per 5-m cell at the first SVP range: what a CTD fit sees.
  std::printf("\nprior at r = 0 (SVP grid): depth, sigma, |dc̄/dz| of the cell below\n");
  for (size_t iz = 0; iz + 1 < inst.svp.mean_m_s.z.x.size(); ++iz) {
    const double z0 = inst.svp.mean_m_s.z.x[iz], z1 = inst.svp.mean_m_s.z.x[iz + 1];
    if (z0 > reach) break;
    const double g = std::abs(inst.svp.mean_m_s.at(0, z1) - inst.svp.mean_m_s.at(0, z0)) / (z1 - z0);
    std::printf("  z %5.1f m  sigma %5.3f m/s  |dc/dz| %5.3f 1/s\n", z0, inst.svp.sigma_m_s.at(0, z0), g);
  }
  sim::TruthOptions to;
  to.seed = inst.yoyo.seed;
  const sim::TruthSet truths(model, to);
  const std::vector<std::pair<int, double>> ctls{{10, 0.1}, {20, 0.5}, {40, 1.3}, {40, 1.7}, {20, HUGE_VAL}};
  std::printf("\nper controller, mean over %d truths (seed %llu):\n", T, static_cast<unsigned long long>(inst.yoyo.seed));
  for (const auto& [p, g] : ctls) {
    double turns = 0, adaptive = 0, in_band = 0, below = 0, above = 0, samples = 0, zmin = 0, zmax = 0;
    double off_bottom = 0, off_top = 0, nb = 0, nt = 0;
    double red_tl[4] = {0, 0, 0, 0}, red_svp[3] = {0, 0, 0}, total_tl = 0, check = 0;
    for (int t = 0; t < T; ++t) {
      sim::YoyoController ctl(p, g);
      const sim::Track tr = sim::fly(inst, ctl, truths, t);
      turns += tr.turns();
      double lo = 1e9, hi = -1e9;
      for (const auto& smp : tr.samples) {
        const int node = grid.nearest(smp.r_m, smp.z_m);
        const double sg = model.node_sigma(node);
        const double zpk = peak_depth(smp.r_m);
        if (sg >= smax / 2) ++in_band;
        else if (smp.z_m > zpk) ++below;
        else ++above;
        lo = std::min(lo, smp.z_m);
        hi = std::max(hi, smp.z_m);
      }
      samples += static_cast<double>(tr.samples.size());
      zmin += lo;
      zmax += hi;
      // Adaptive turns relative to the sigma peak of the OA column (bilinear sigma at the OA nodes).
      for (size_t k = 0; k < tr.vertices.size(); ++k) {
        if (tr.kinds[k] != sim::VertexKind::Adaptive) continue;
        ++adaptive;
        const double r = tr.vertices[k].x(), z = tr.vertices[k].y();
        const int ir = std::clamp(static_cast<int>(std::lround(r / grid.dr())), 0, grid.nr() - 1);
        double best = -1, zb = 0;
        for (int iz = 0; iz < grid.nz(); ++iz)
          if (model.node_sigma(grid.node(ir, iz)) > best) best = model.node_sigma(grid.node(ir, iz)), zb = grid.depth(grid.node(ir, iz));
        const bool bottom = k > 0 && tr.vertices[k - 1].y() < z;  // was diving: turned up below the layer
        if (bottom) off_bottom += z - zb, ++nb;
        else off_top += z - zb, ++nt;
      }
      const oa::DataSet d = sim::project_track(grid, tr);
      const Eigen::MatrixXd UR = model.ur(d);
      double r4[4];
      split(UR, r4);
      for (int b = 0; b < 4; ++b) red_tl[b] += r4[b] / T;
      for (int i = 0; i < n; ++i) red_svp[band[i]] += model.weights()[i] * UR(i, i) / T;
      total_tl += (r4[0] + r4[1] + r4[2] + r4[3]) / T;
      check += lin.reduction(d) / T;
    }
    std::printf("\n(p, gamma) = (%d, %g): %.1f turns (%.1f adaptive), %.0f samples, depth %.1f-%.1f m\n", p, g, turns / T,
                adaptive / T, samples / T, zmin / T, zmax / T);
    std::printf("  samples: %.1f %% in the sigma band, %.1f %% above, %.1f %% below\n", 100 * in_band / samples,
                100 * above / samples, 100 * below / samples);
    if (nb + nt > 0)
      std::printf("  adaptive turns: bottom %.1f m below the sigma peak (%.0f), top %.1f m above it (%.0f)\n",
                  nb ? off_bottom / nb : 0.0, nb / T, nt ? -off_top / nt : 0.0, nt / T);
    std::printf("  TLr reduction %.6g (check: linear_tl %.6g) = blocks above %.5g, band %.5g, below %.5g, cross %.5g\n",
                total_tl, check, red_tl[0], red_tl[1], red_tl[2], red_tl[3]);
    std::printf("  SVP reduction Σ w UR_ii: above %.5g, band %.5g, below %.5g ((m/s)^2*m^2)\n", red_svp[0], red_svp[1],
                red_svp[2]);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--study") == 0) return study(argc, argv);
    else if (std::strcmp(argv[i], "--physics") == 0) return physics(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
