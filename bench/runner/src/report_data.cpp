#include "report_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "areabench/instance.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/params.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "report_text.hpp"

namespace areabench::runner {

using json = nlohmann::json;

namespace {

// 15 colour-blind-safe hues: Okabe-Ito (8, black last) then Paul Tol's muted set (7).
const char* kHues[] = {"#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442", "#000000",
                       "#332288", "#88CCEE", "#117733", "#999933", "#882255", "#AA4499", "#44AA99"};
constexpr int kNumHues = sizeof kHues / sizeof kHues[0];
constexpr int kNumMarkers = 7;

// A chart number: 6 significant digits (the page shows at most 4), non-finite as null.
json num6(double v) {
  if (!std::isfinite(v)) return nullptr;
  if (v == 0) return 0.0;
  return std::stod(fmt::format("{:.6g}", v));
}
json exact(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string base_problem(const std::string& spec) { return spec.substr(0, spec.find(':')); }

json curves(const std::vector<Curve1D>& cs) {
  json out = json::array();
  for (const auto& c : cs) {
    json pts = json::array();
    for (const auto& [x, y] : c.points) pts.push_back({num6(x), num6(y)});
    out.push_back({{"solver", c.solver}, {"points", pts}});
  }
  return out;
}

// COCO-style time targets: gaps 10^0, 10^-0.2, ..., 10^-6 and exactly 0 (32 targets).
std::vector<double> many_targets() {
  std::vector<double> t;
  for (int k = 0; k <= 30; ++k) t.push_back(std::pow(10.0, -k / 5.0));
  t.push_back(0.0);
  return t;
}

// Fixed-budget view: per solver, the ECDF of the final gap of its runs (a run without a value
// never reaches any gap: the curve ends below 1). x: gap (fraction), y: share of runs.
json final_gap_ecdf(const std::vector<const StoredRun*>& runs, const Comparison& C, const std::vector<std::string>& solvers) {
  std::map<std::pair<std::string, std::string>, const CompareGroup*> group;
  for (const auto& G : C.groups) group[{G.instance_hash, G.problem}] = &G;
  json out = json::array();
  for (const auto& s : solvers) {
    std::vector<double> gaps;
    int n = 0;
    for (const auto* r : runs) {
      if (r->solver != s || r->status == SolveStatus::Unsupported) continue;
      ++n;
      const auto it = group.find({r->instance_hash, r->problem});
      if (r->has_value && it != group.end() && it->second->has_reference)
        gaps.push_back(relative_gap(r->value, it->second->reference, it->second->sense));
    }
    if (n == 0) continue;
    std::sort(gaps.begin(), gaps.end());
    json pts = json::array();
    for (size_t i = 0; i < gaps.size(); ++i)
      if (i + 1 == gaps.size() || gaps[i + 1] != gaps[i]) pts.push_back({num6(std::max(0.0, gaps[i])), num6(double(i + 1) / n)});
    out.push_back({{"solver", s}, {"points", pts}, {"runs", n}});
  }
  return out;
}

// Profiles and ECDFs of one set of runs (a problem, or a problem's family).
json curve_set(const std::vector<const StoredRun*>& subset, const CompareOptions& co) {
  std::vector<StoredRun> runs;
  runs.reserve(subset.size());
  for (const auto* r : subset) runs.push_back(*r);
  const Comparison C = compare(runs, co);
  CompareOptions many = co;
  many.target_gaps = many_targets();
  const Comparison CM = compare(runs, many);
  std::set<std::string> instances;
  for (const auto& G : C.groups) instances.insert(G.instance_hash);
  return {{"groups", C.groups.size()},
          {"runs", runs.size()},
          {"quality_profile", curves(C.quality_profile)},
          {"time_profile", curves(C.time_profile)},
          {"ecdf_time", curves(CM.ecdf)},
          {"ecdf_evaluations", curves(C.ecdf_evaluations)},
          {"final_gap", final_gap_ecdf(subset, C, C.solvers)},
          {"solved_gap", co.solved_gap},
          {"time_targets", many.target_gaps.size()},
          {"evaluation_targets", co.evaluation_targets.size()}};
}

// Anytime curves of a group: per solver the median and quartiles of the best-so-far gap (%) over
// the repetitions at 61 log-spaced times.
json anytime(const CompareGroup& G, const std::vector<const StoredRun*>& M, const std::vector<std::string>& solvers) {
  json out = json::object();
  if (!G.has_reference) return out;
  double tmin = std::numeric_limits<double>::infinity(), tmax = 0;
  for (const auto* r : M)
    if (!r->progress.empty()) {
      tmin = std::min(tmin, std::max(1e-6, r->progress.front().elapsed_s));
      tmax = std::max({tmax, r->wall_s, r->progress.back().elapsed_s});
    }
  if (!std::isfinite(tmin) || tmax <= 0) return out;
  tmax = std::max(tmax, tmin * 1.01);
  constexpr int kSteps = 60;
  for (const auto& s : solvers) {
    std::vector<const StoredRun*> R;
    for (const auto* r : M)
      if (r->solver == s && r->status != SolveStatus::Unsupported && (!r->progress.empty() || r->has_value)) R.push_back(r);
    if (R.empty()) continue;
    json t = json::array(), q1 = json::array(), q2 = json::array(), q3 = json::array();
    for (int k = 0; k <= kSteps; ++k) {
      const double tk = tmin * std::pow(tmax / tmin, static_cast<double>(k) / kSteps);
      std::vector<double> gaps;
      for (const auto* r : R) {
        double g = std::numeric_limits<double>::infinity();
        for (const auto& e : r->progress)
          if (e.elapsed_s <= tk) g = relative_gap(e.best_value, G.reference, G.sense);
        if (r->progress.empty() && r->has_value && r->wall_s <= tk) g = relative_gap(r->value, G.reference, G.sense);
        gaps.push_back(g);
      }
      std::sort(gaps.begin(), gaps.end());
      t.push_back(num6(tk));
      q1.push_back(num6(100 * quantile(gaps, 0.25)));
      q2.push_back(num6(100 * quantile(gaps, 0.5)));
      q3.push_back(num6(100 * quantile(gaps, 0.75)));
    }
    out[s] = {{"runs", R.size()}, {"t_s", t}, {"q1_pct", q1}, {"median_pct", q2}, {"q3_pct", q3}};
  }
  return out;
}

// σ and var(TLr) maps: boxes [r0, r1, z0, z1] (m), the prior and each solver's posterior after its
// best path; one colour scale [0, max] over every panel of the map.
json maps(const CompareGroup& G, const Instance& inst, const std::map<std::string, const StoredRun*>& best) {
  json out = json::object();
  json bathy = json::array();
  for (const auto& [r, z] : inst.section.bathymetry_m.pts)
    if (r <= inst.section.max_range_m + 1e-9) bathy.push_back({num6(r), num6(z)});
  out["seabed_m"] = bathy;
  out["max_range_m"] = inst.section.max_range_m;
  json paths = json::object();
  for (const auto& [s, r] : best) {
    json p = json::array();
    for (size_t k = 0; k < r->path_m.size(); ++k) p.push_back({num6(k * inst.graph.stage_spacing_m), num6(r->path_m[k])});
    paths[s] = {{"path_m", p}, {"value", exact(r->value)}, {"run", r->id}};
  }
  out["paths"] = paths;
  auto panels = [&](const std::string& key, const std::string& title, const std::string& unit, json boxes,
                    const std::function<std::vector<double>(const StoredRun*)>& values) {
    json post = json::object();
    double vmax = 0;
    std::vector<double> prior;
    try {
      prior = values(nullptr);
    } catch (const std::exception&) {
      return;
    }
    for (double v : prior) vmax = std::max(vmax, std::isfinite(v) ? v : 0.0);
    json pj = json::array();
    for (double v : prior) pj.push_back(num6(v));
    for (const auto& [s, r] : best) {
      std::vector<double> v;
      try {
        v = values(r);
      } catch (const std::exception&) {
        continue;  // a path the objective no longer accepts: no panel
      }
      json a = json::array();
      for (double x : v) {
        a.push_back(num6(x));
        vmax = std::max(vmax, std::isfinite(x) ? x : 0.0);
      }
      post[s] = a;
    }
    out[key] = {{"title", title}, {"unit", unit}, {"boxes", boxes}, {"prior", pj}, {"posterior", post}, {"scale", {0.0, num6(vmax)}}};
  };
  {
    const oa::SvpVarianceObjective obj(inst);
    const auto& model = obj.model();
    const Field2D& S = inst.svp.sigma_m_s;
    const int nz = static_cast<int>(S.z.size());
    json boxes = json::array();
    for (int i = 0; i < model.size(); ++i) {
      const int g = model.svp_grid_index(i), ir = g / nz, iz = g % nz;
      boxes.push_back({num6(S.r.x[ir] - half_width(S.r.x, ir, true)), num6(S.r.x[ir] + half_width(S.r.x, ir, false)),
                       num6(S.z.x[iz] - half_width(S.z.x, iz, true)), num6(S.z.x[iz] + half_width(S.z.x, iz, false))});
    }
    panels("sigma", "σ of the SVP (Eq. 5.9: √(σ² − UR_ii + Λc2))", "m/s", boxes, [&](const StoredRun* r) {
      const Eigen::VectorXd v = r ? obj.posterior_sigma(r->path_m) : model.sigma();
      return std::vector<double>(v.data(), v.data() + v.size());
    });
  }
  if (base_problem(G.problem) == "linear_tl_path") {
    try {
      const tl::LinearTlObjective lt(inst, tl::jacobian_options(Params("linear_tl", tl::jacobian_param_specs(), {})));
      const tl::TlGrid& T = lt.setup().grid;
      json boxes = json::array();
      for (int q = 0; q < T.size(); ++q) {
        const auto ir = static_cast<size_t>(T.range_index[q]), iz = static_cast<size_t>(T.depth_index[q]);
        boxes.push_back({num6(T.range(q) - half_width(T.ranges_m, ir, true)), num6(T.range(q) + half_width(T.ranges_m, ir, false)),
                         num6(T.depth(q) - half_width(T.depths_m, iz, true)), num6(T.depth(q) + half_width(T.depths_m, iz, false))});
      }
      panels("var_tl", "var(TLr) = diag(A Λ Aᵀ) (Eq. 5.29)", "dB²", boxes, [&](const StoredRun* r) {
        const Eigen::VectorXd v = r ? lt.posterior_variance_map(r->path_m) : lt.prior_variance_map();
        return std::vector<double>(v.data(), v.data() + v.size());
      });
    } catch (const std::exception&) {
      // No acoustic set-up usable here: the σ map alone.
    }
  }
  return out;
}

const CellSignificance* find_sig(const Significance& S, const CompareCell& c) {
  for (const auto& s : S.cells)
    if (s.instance == c.instance && s.problem == c.problem && s.solver == c.solver) return &s;
  return nullptr;
}

std::string pct_text(double f) {
  if (!std::isfinite(f)) return "-";
  if (f == 0) return "0 %";
  return fmt::format("{:.3g} %", 100 * f);
}

}  // namespace

// Quantile q of sorted values (linear between neighbours); +inf entries sort last and make every
// quantile touching them +inf (a run without a solution yet is the worst).
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos)), hi = std::min(sorted.size() - 1, lo + 1);
  const double frac = pos - static_cast<double>(lo);
  if (!std::isfinite(sorted[lo]) || (frac > 0 && !std::isfinite(sorted[hi]))) return std::numeric_limits<double>::infinity();
  return frac > 0 ? sorted[lo] + frac * (sorted[hi] - sorted[lo]) : sorted[lo];
}

// Half widths of the box around grid node i of an axis (to the neighbours' midpoints).
double half_width(const std::vector<double>& x, size_t i, bool lower) {
  if (x.size() < 2) return 0.5;
  if (lower) return i > 0 ? 0.5 * (x[i] - x[i - 1]) : 0.5 * (x[1] - x[0]);
  return i + 1 < x.size() ? 0.5 * (x[i + 1] - x[i]) : 0.5 * (x[i] - x[i - 1]);
}

int SolverStyle::gnuplot_pointtype() const {
  static const int pt[kNumMarkers] = {7, 5, 9, 13, 11, 15, 4};
  return pt[marker % kNumMarkers];
}

std::map<std::string, SolverStyle> solver_styles(const std::vector<std::string>& solvers) {
  std::map<std::string, SolverStyle> out;
  for (size_t i = 0; i < solvers.size(); ++i) {
    SolverStyle s;
    s.color = kHues[i % kNumHues];
    s.dash = static_cast<int>((i / kNumHues) % 3);
    s.marker = static_cast<int>(i % kNumMarkers);
    out.emplace(solvers[i], s);
  }
  return out;
}

GroupKeys group_keys(const Comparison& C, const std::vector<StoredRun>& runs, int family_figures) {
  GroupKeys k;
  std::map<std::string, std::string> family_of;
  for (const auto& r : runs) family_of.emplace(r.instance_hash, instance_family(r));
  std::set<std::string> used;
  std::map<std::pair<std::string, std::string>, int> drawn;
  for (const auto& G : C.groups) {
    const std::string b = "g-" + file_slug(G.instance + "-" + G.problem, '_');
    std::string u = b;
    for (int n = 2; used.count(u); ++n) u = b + "-" + std::to_string(n);
    used.insert(u);
    k.id.push_back(u);
    const std::string fam = family_of.count(G.instance_hash) ? family_of[G.instance_hash] : "bundled";
    k.family.push_back(fam);
    bool draw = fam == "bundled" || family_figures < 0;
    if (!draw) draw = drawn[{fam, G.problem}]++ < family_figures;
    k.drawn.push_back(draw);
  }
  return k;
}

namespace {

// Provenance: the commit of every experiment against the report's own.
json provenance(const std::vector<StoredRun>& runs, const Comparison& C, const ReportDataOptions& o) {
  const ReportOptions& ro = *o.report;
  std::set<long long> used;
  for (const auto& r : runs) used.insert(r.experiment_id);
  json ex = json::array();
  std::set<std::string> commits;
  for (const auto& e : ro.experiments) {
    if (!used.count(e.id)) continue;
    commits.insert(e.git_commit);
    ex.push_back({{"id", e.id}, {"suite", e.suite}, {"suite_file", e.suite_file}, {"seed", e.suite_seed}, {"date", e.date},
                  {"commit", e.git_commit}, {"build", e.build_type}, {"compiler", e.compiler}, {"host", e.host},
                  {"cpu", e.cpu}, {"cores", e.cores}, {"jobs", e.jobs}, {"ranks", e.ranks}, {"command", e.command},
                  {"load_avg", e.load_avg}});
  }
  json warnings = json::array();
  for (const auto& c : commits)
    if (c != o.report_commit)
      warnings.push_back("runs of this report were made by commit " + c + ", the report was written by commit " +
                         o.report_commit + ": the numbers come from the older binary");
  if (commits.size() > 1) warnings.push_back("the runs come from " + std::to_string(commits.size()) + " different commits");
  return {{"report_commit", o.report_commit}, {"report_version", o.report_version},
                       {"report_date", o.report_date},     {"report_host", o.report_host},
                       {"report_load_avg", o.report_load}, {"database", ro.database},
                       {"runs", runs.size()},              {"groups", C.groups.size()},
                       {"experiments", ex},                {"warnings", warnings}};
}

// One group's leaderboard cells: the median gap over the runs (bootstrap CI beside it), else the
// mean; the best of the row; statuses, means, a proven optimum.
json group_cells(const Comparison& C, const Significance& S, const CompareGroup& G) {
  json cells = json::object();
  // The leaderboard's number: the median gap over the runs (bootstrap CI beside it), else the mean.
  auto shown_gap = [&](const CompareCell& c) {
    const CellSignificance* s = find_sig(S, c);
    return s && std::isfinite(s->gap_median) ? s->gap_median : c.gap_mean;
  };
  double best_gap = std::numeric_limits<double>::infinity();
  for (int ci : G.cells) {
    const CompareCell& c = C.cells[ci];
    if (c.with_value > 0 && std::isfinite(shown_gap(c))) best_gap = std::min(best_gap, shown_gap(c));
  }
  for (int ci : G.cells) {
    const CompareCell& c = C.cells[ci];
    json cell = {{"runs", c.runs}, {"with_value", c.with_value}, {"statuses", c.statuses}};
    if (!c.objectives.empty()) {
      cell["value_mean"] = exact(c.objectives.front().mean);
      cell["value_sd"] = exact(c.objectives.front().sd);
    }
    cell["gap_mean"] = exact(c.gap_mean);
    cell["gap_sd"] = exact(c.gap_sd);
    cell["gap_best"] = exact(c.gap_best);
    if (const auto* s = find_sig(S, c)) {
      cell["gap_median"] = exact(s->gap_median);
      cell["gap_ci"] = {exact(s->gap_lo), exact(s->gap_hi)};
      cell["deterministic"] = s->deterministic;
    }
    cell["wall_mean_s"] = exact(c.wall_mean);
    cell["evaluations_mean"] = exact(c.evals_mean);
    cell["best"] = c.with_value > 0 && std::isfinite(shown_gap(c)) && shown_gap(c) <= best_gap * (1 + 1e-12) + 1e-12;
    cell["optimal"] = c.statuses.count("optimal") > 0;
    cells[c.solver] = cell;
  }
  return cells;
}

// One group: its leaderboard row and, for the explorer, per-run final gaps, anytime curves, maps
// (drawn groups) and print figures.
json group_entry(const std::vector<StoredRun>& runs, const Comparison& C, const Significance& S, const GroupKeys& keys,
                 size_t gi, const std::map<std::string, std::vector<ReportFigure>>& figures) {
  const CompareGroup& G = C.groups[gi];
  const std::string bp = base_problem(G.problem);
  std::vector<const StoredRun*> M;
  for (const auto& r : runs)
    if (r.instance_hash == G.instance_hash && r.problem == G.problem) M.push_back(&r);
  const bool proven = G.has_reference && (G.reference_source == "optimal run" ||
                                          (G.has_bound && std::isfinite(G.reference_gap_to_bound) && G.reference_gap_to_bound <= 1e-9));
  const json cells = group_cells(C, S, G);
  json g = {{"id", keys.id[gi]},
            {"instance", G.instance},
            {"family", keys.family[gi]},
            {"problem", G.problem},
            {"problem_base", bp},
            {"objective", G.objective},
            {"unit", G.unit},
            {"sense", G.sense == Sense::Maximize ? "max" : "min"},
            {"reference", G.has_reference ? exact(G.reference) : json(nullptr)},
            {"reference_source", G.reference_source},
            {"proven_optimal", proven},
            {"bound", G.has_bound ? exact(G.bound) : json(nullptr)},
            {"bound_source", G.bound_source},
            {"reference_gap_to_bound", exact(G.reference_gap_to_bound)},
            {"nodes", G.nodes},
            {"stages", G.stages},
            {"levels", G.levels},
            {"paths", G.paths},
            {"cells", cells}};
  // Details for the explorer: per-run final gaps, anytime curves; maps for drawn groups.
  json run_gaps = json::object();
  for (const auto* r : M)
    if (r->has_value && G.has_reference) run_gaps[r->solver].push_back(num6(relative_gap(r->value, G.reference, G.sense)));
  g["run_gaps"] = run_gaps;
  g["drawn"] = static_cast<bool>(keys.drawn[gi]);
  if (keys.drawn[gi]) {
    g["anytime"] = anytime(G, M, C.solvers);
    std::map<std::string, const StoredRun*> best;
    for (const auto* r : M) {
      if (!r->has_value || r->path_m.empty()) continue;
      auto& b = best[r->solver];
      if (!b || (G.sense == Sense::Minimize ? r->value < b->value : r->value > b->value)) b = r;
    }
    const Instance* inst = M.empty() ? nullptr : M.front()->parsed.get();
    if (inst && !best.empty() && (bp == "svp_path" || bp == "linear_tl_path")) g["maps"] = maps(G, *inst, best);
  }
  json figs = json::array();
  if (const auto it = figures.find(keys.id[gi]); it != figures.end())
    for (const auto& f : it->second) figs.push_back({{"file", f.name + ".svg"}, {"title", f.title}, {"caption", f.caption}});
  g["figures"] = figs;
  return g;
}

// One problem: rows, rank rows per family, claims, curves for the whole problem and per family.
json problem_entry(const std::string& bp, const std::vector<size_t>& group_indices, const std::vector<StoredRun>& runs,
                   const Comparison& C, const Significance& S, const GroupKeys& keys, const CompareOptions& co) {
  json p = {{"name", bp}};
  json rows = json::array();
  std::set<std::string> specs;
  std::map<std::string, std::vector<size_t>> families;
  for (size_t gi : group_indices) {
    rows.push_back(keys.id[gi]);
    specs.insert(C.groups[gi].problem);
    families[keys.family[gi]].push_back(gi);
  }
  p["rows"] = rows;
  std::set<std::string> present;
  for (size_t gi : group_indices)
    for (int ci : C.groups[gi].cells) present.insert(C.cells[ci].solver);
  json solvers = json::array();
  for (const auto& s : C.solvers)
    if (present.count(s)) solvers.push_back(s);
  p["solvers"] = solvers;
  json ranks = json::array();
  for (const auto& f : S.families) {
    if (!specs.count(f.problem)) continue;
    json mr = json::object();
    for (size_t i = 0; i < f.solvers.size(); ++i) mr[f.solvers[i]] = exact(f.mean_ranks[i]);
    json sig = json::array();
    for (size_t i = 0; i < f.solvers.size(); ++i)
      for (size_t j = 0; j < f.solvers.size(); ++j)
        if (i != j && f.p < S.options.alpha && f.mean_ranks[j] - f.mean_ranks[i] > f.nemenyi_cd)
          sig.push_back({f.solvers[i], f.solvers[j]});
    ranks.push_back({{"family", f.family}, {"problem", f.problem}, {"instances", f.instances}, {"mean_ranks", mr},
                     {"friedman_chi2", exact(f.chi2)}, {"friedman_p", exact(f.p)}, {"nemenyi_cd", exact(f.nemenyi_cd)},
                     {"alpha", S.options.alpha}, {"better", sig}});
  }
  p["ranks"] = ranks;
  json claims = json::array();
  for (const auto& c : S.claims) {
    const bool mine = specs.count(c.problem) || c.problem.find(bp) != std::string::npos;
    if (!mine) continue;
    claims.push_back({{"family", c.family}, {"problem", c.problem}, {"claim", c.claim}, {"figure", c.figure},
                      {"instances", c.instances}, {"holds", c.holds}, {"lo", exact(c.lo)}, {"hi", exact(c.hi)}});
  }
  p["claims"] = claims;
  // Curves: the whole problem, then each family of it (when there is more than one).
  json sets = json::array();
  auto subset_of = [&](const std::vector<size_t>& gis) {
    std::set<std::pair<std::string, std::string>> keyset;
    for (size_t gi : gis) keyset.insert({C.groups[gi].instance_hash, C.groups[gi].problem});
    std::vector<const StoredRun*> sub;
    for (const auto& r : runs)
      if (keyset.count({r.instance_hash, r.problem})) sub.push_back(&r);
    return sub;
  };
  {
    json cs = curve_set(subset_of(group_indices), co);
    cs["family"] = "all";
    sets.push_back(cs);
  }
  if (families.size() > 1)
    for (const auto& [fam, gis] : families) {
      json cs = curve_set(subset_of(gis), co);
      cs["family"] = fam;
      sets.push_back(cs);
    }
  p["curves"] = sets;
  return p;
}

}  // namespace

json report_data(const std::vector<StoredRun>& runs, const Comparison& C, const Significance& S, const GroupKeys& keys,
                 const std::map<std::string, SolverStyle>& styles,
                 const std::map<std::string, std::vector<ReportFigure>>& figures, const ReportDataOptions& o) {
  json doc;
  doc["schema"] = 1;
  doc["provenance"] = provenance(runs, C, o);
  json sv = json::array();
  for (const auto& s : C.solvers) {
    const SolverStyle& st = styles.at(s);
    sv.push_back({{"name", s}, {"color", st.color}, {"dash", st.dash}, {"marker", st.marker}});
  }
  doc["solvers"] = sv;
  // Groups: leaderboard rows, and their details for the explorer.
  json groups = json::object();
  std::map<std::string, std::vector<size_t>> by_problem;  // base problem -> group indices
  std::vector<std::string> problem_order;
  for (size_t gi = 0; gi < C.groups.size(); ++gi) {
    const std::string bp = base_problem(C.groups[gi].problem);
    if (!by_problem.count(bp)) problem_order.push_back(bp);
    by_problem[bp].push_back(gi);
    groups[keys.id[gi]] = group_entry(runs, C, S, keys, gi, figures);
  }
  doc["groups"] = groups;
  json problems = json::array();
  for (const auto& bp : problem_order) problems.push_back(problem_entry(bp, by_problem[bp], runs, C, S, keys, o.report->compare));
  doc["problems"] = problems;
  // "What this shows": from the rows' cells, the rank rows and the claims.
  for (auto& p : doc["problems"]) {
    json withrows = p;
    json rowdata = json::array();
    for (const auto& id : p["rows"]) rowdata.push_back(doc["groups"][id.get<std::string>()]);
    withrows["row_data"] = rowdata;
    p["summary"] = problem_summary_text(withrows);
  }
  return doc;
}

json leaderboard_only(const json& data) {
  json out = {{"schema", data["schema"]}, {"provenance", data["provenance"]}, {"solvers", data["solvers"]}};
  json problems = json::array();
  for (const auto& p : data["problems"]) {
    json q = p;
    q.erase("curves");
    problems.push_back(q);
  }
  out["problems"] = problems;
  json groups = json::object();
  for (const auto& [id, g] : data["groups"].items()) {
    json h = g;
    for (const char* k : {"anytime", "maps", "run_gaps", "figures", "drawn"}) h.erase(k);
    groups[id] = h;
  }
  out["groups"] = groups;
  return out;
}

std::string problem_summary_text(const json& p) {
  if (!p.contains("row_data")) return "";
  const auto& rows = p["row_data"];
  const int n = static_cast<int>(rows.size());
  std::map<std::string, int> wins;
  std::map<std::string, int> within1;  // rows with a gap <= 1 %
  std::map<std::string, int> present;
  int proven = 0;
  for (const auto& g : rows) {
    if (g.value("proven_optimal", false)) ++proven;
    for (const auto& [s, c] : g["cells"].items()) {
      ++present[s];
      if (c.value("best", false)) ++wins[s];
      if (c.contains("gap_mean") && c["gap_mean"].is_number() && c["gap_mean"].get<double>() <= 0.01) ++within1[s];
    }
  }
  std::string out = std::to_string(n) + " (instance, problem) row" + (n == 1 ? "" : "s") + ", " + std::to_string(proven) +
                    " with a proven optimum. ";
  std::vector<std::pair<int, std::string>> w;
  for (const auto& [s, k] : wins) w.emplace_back(-k, s);
  std::sort(w.begin(), w.end());
  if (!w.empty()) {
    out += "Best (smallest median gap, ties shared): ";
    for (size_t i = 0; i < w.size() && i < 3; ++i)
      out += (i ? ", " : "") + w[i].second + " on " + std::to_string(-w[i].first) + " of " + std::to_string(present[w[i].second]);
    out += ". ";
  }
  std::vector<std::string> everywhere;
  for (const auto& [s, k] : within1)
    if (k == present[s] && k == n && n > 0) everywhere.push_back(s);
  if (!everywhere.empty()) {
    out += "Within 1 % of the reference on every row: ";
    for (size_t i = 0; i < everywhere.size(); ++i) out += (i ? ", " : "") + everywhere[i];
    out += ". ";
  }
  for (const auto& r : p["ranks"]) {
    const double pv = r["friedman_p"].is_number() ? r["friedman_p"].get<double>() : 1.0;
    const double alpha = r["alpha"].get<double>();
    out += "Family " + r["family"].get<std::string>() + " (" + r["problem"].get<std::string>() + ", " +
           std::to_string(r["instances"].get<int>()) + " instances): ";
    if (pv >= alpha) {
      out += "Friedman p = " + fmt::format("{:.3g}", pv) + ", no significant difference in ranks. ";
    } else {
      out += "Friedman p = " + fmt::format("{:.3g}", pv) + "; " + std::to_string(r["better"].size()) +
             " pair(s) differ by more than the Nemenyi CD " + fmt::format("{:.3g}", r["nemenyi_cd"].get<double>()) + ". ";
    }
  }
  for (const auto& c : p["claims"]) {
    out += "Fig. " + c["figure"].get<std::string>() + " (" + c["family"].get<std::string>() + "): \"" +
           c["claim"].get<std::string>() + "\" holds on " + std::to_string(c["holds"].get<int>()) + "/" +
           std::to_string(c["instances"].get<int>()) + " instances (Wilson " +
           pct_text(c["lo"].is_number() ? c["lo"].get<double>() : NAN) + " to " +
           pct_text(c["hi"].is_number() ? c["hi"].get<double>() : NAN) + "). ";
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace areabench::runner
