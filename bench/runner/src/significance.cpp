#include "areabench/runner/significance.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "areabench/runner/statistics.hpp"
#include "areabench/runner/suite.hpp"
#include "report_text.hpp"

namespace areabench::runner {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool minimizing(Sense sense) { return sense == Sense::Minimize; }

// +1 when a is better than b for the sense, -1 when worse, 0 on a tie (1e-12 relative).
int compare_values(double a, double b, Sense sense) {
  if (std::abs(a - b) <= 1e-12 * std::max({1.0, std::abs(a), std::abs(b)})) return 0;
  return (minimizing(sense) ? a < b : a > b) ? 1 : -1;
}

std::string show(double v, fmt::format_string<double> f = "{:.6g}") {
  if (!std::isfinite(v)) return "-";
  return fmt::vformat(fmt::string_view(f), fmt::make_format_args(v));  // f checked at compile time
}
std::string pct(double v) { return std::isfinite(v) ? show(100 * v, "{:.3g}") + " %" : "-"; }

struct Key {
  std::string hash, problem, solver;
  bool operator<(const Key& o) const { return std::tie(hash, problem, solver) < std::tie(o.hash, o.problem, o.solver); }
};

// The orderings the thesis's figures show between the solver specs the suites run ("lookback" is
// the 1-step look-back, "static" the routing base path). The TLr figures 9-15 / 9-17 order the
// paths as the SVP figures 9-13 / 9-16 do (9-15: 2-step 359.5 >= yoyo 359.3 >= 1-step 350.9 >>
// predetermined 161.4 dB², 9-17: 1-step 175.7 > yoyo 156.4 > predetermined 98.1 dB²) and add the
// routing policy, which beats its base path and the yoyo (295.3 >= 295.0 and 292.6; 196.8 >=
// 195.8 and 158.2). `bare`: b and a match a run's solver by its name before ':' when exactly one
// configuration of it ran on the instance (the routing suites set T_train etc.).
// Fig. 9-18 / 9-19 (the grid optimum of (p, gamma) beats the empirical (20, 0.5)) holds by
// construction for a solver that searches a set containing the empirical pair on the evaluator
// that scores it; the non-trivial form is across evaluators (yoyo_claims below).
struct Claim {
  const char* problem;
  const char* figure;
  const char* a;
  const char* b;
  const char* kind;
  bool bare;
};
constexpr Claim kClaims[] = {
    {"svp_path", "9-13", "lookback:n=2", "yoyo", ">=", false},
    {"svp_path", "9-13", "yoyo", "lookback", ">=", false},
    {"svp_path", "9-13, 9-16", "lookback", "predetermined", ">>", false},
    {"svp_path", "9-16", "lookback", "yoyo", ">", false},
    {"svp_path", "9-16", "yoyo", "predetermined", ">", false},
    {"linear_tl_path", "9-15", "lookback:n=2", "yoyo", ">=", false},
    {"linear_tl_path", "9-15", "yoyo", "lookback", ">=", false},
    {"linear_tl_path", "9-15, 9-17", "lookback", "predetermined", ">>", false},
    {"linear_tl_path", "9-17", "lookback", "yoyo", ">", false},
    {"linear_tl_path", "9-17", "yoyo", "predetermined", ">", false},
    {"adaptive_routing", "9-15, 9-17", "kernel_q", "static", ">=", true},
    {"adaptive_routing", "9-15, 9-17", "kernel_q", "static:base=yoyo", ">=", true},
};

// The name before the first ':' of a problem or solver spec ("adaptive_routing:test_truths=16" -> "adaptive_routing").
std::string bare_name(const std::string& spec) { return spec.substr(0, spec.find(':')); }

bool claim_holds(double a, double b, const std::string& kind, Sense sense) {
  const int c = compare_values(a, b, sense);
  if (std::string(kind) == ">=") return c >= 0;
  if (std::string(kind) == ">") return c > 0;
  // ">>": at least 10 % better relative to b.
  const double rel = minimizing(sense) ? (b - a) / std::max(std::abs(b), 1e-300) : (a - b) / std::max(std::abs(b), 1e-300);
  return rel >= 0.1;
}

// The evaluator of a yoyo_params problem spec ("yoyo_params:evaluator=mc,truths=20" -> "mc";
// the default is linear).
std::string yoyo_evaluator(const std::string& problem) {
  const auto k = problem.find("evaluator=");
  if (k == std::string::npos) return "linear";
  const auto e = problem.find(',', k);
  return problem.substr(k + 10, e == std::string::npos ? std::string::npos : e - k - 10);
}

// Whether the grid point x is (p, gamma), to 1e-9 relative (gamma may be inf).
// What a grid run recorded at (p, gamma): (value, standard error, paired SE of the difference to
// the default point); NaN when absent.
struct GridValue {
  double f = kNaN, se = kNaN, dse = kNaN;
};
GridValue grid_value_at(const StoredRun& run, double p, double g) {
  const ScoredPoint* q = find_point(run.study, {p, g});
  return q ? GridValue{q->f, q->se, q->dse} : GridValue{};
}

// Fig. 9-18 / 9-19 across evaluators, per family: the thesis picks (p, gamma) on a cheap
// evaluator (the linearised TL, Eq. 5.29) and shows it beats the empirical pair, the truth being
// Monte-Carlo PE (Eq. 5.23). For every cheap yoyo_params problem (evaluator linear or svp) and
// every mc problem with grid runs on one instance: (1) the cheap grid optimum, scored by the mc
// grid run's value at that point, is at least as good as the instance's empirical pair scored
// the same way; (2) the cheap evaluator chooses the mc grid optimum. An instance counts when both
// grid runs exist and the mc run recorded the values at both points (first repetition). (3) as
// (1), decided: the gain is at least z = Φ⁻¹(1 − alpha/2) standard errors of the difference —
// paired over the truths (the study's dse, recorded when the empirical pair is the problem's
// default point and was scored), else, for runs recorded without it, unpaired,
// sqrt(se_choice² + se_empirical²), which ignores the correlation of the two points' per-truth
// values (it can be larger or smaller than the paired error: measured both ways on mb06-b5);
// each kind is its own claim row. Instances with neither are left out of (3).
void yoyo_claims(const std::vector<StoredRun>& runs, const SignificanceOptions& o, Significance& S) {
  namespace st = stats;
  std::map<std::pair<std::string, std::string>, const StoredRun*> grid;  // (hash, problem)
  for (const auto& r : runs) {
    if (bare_name(r.problem) != "yoyo_params" || bare_name(r.solver) != "grid" || !r.has_value || r.params.size() != 2)
      continue;
    auto& g = grid[{r.instance_hash, r.problem}];
    if (!g || r.repetition < g->repetition) g = &r;
  }
  struct Tally {
    int n1 = 0, h1 = 0, n2 = 0, h2 = 0, n3 = 0, h3 = 0, n4 = 0, h4 = 0;  // 3: paired, 4: unpaired
  };
  const double z = boost::math::quantile(boost::math::normal(), 1 - o.alpha / 2);
  std::map<std::tuple<std::string, std::string, std::string>, Tally> tally;  // (family, cheap, mc)
  for (const auto& [key, cheap] : grid) {
    if (yoyo_evaluator(key.second) == "mc") continue;
    for (const auto& [key2, mc] : grid) {
      if (key2.first != key.first || yoyo_evaluator(key2.second) != "mc") continue;
      Tally& t = tally[{instance_family(*cheap), key.second, key2.second}];
      const GridValue choice = grid_value_at(*mc, cheap->params[0], cheap->params[1]);
      const double at_choice = choice.f, se_choice = choice.se;
      if (!std::isfinite(at_choice)) continue;
      ++t.n2;
      t.h2 += compare_values(at_choice, mc->value, mc->sense) >= 0;
      if (!mc->parsed) continue;
      const YoyoSpec& Y = mc->parsed->yoyo;
      const GridValue emp = grid_value_at(*mc, Y.empirical_p, Y.empirical_gamma_per_s);
      const double at_emp = emp.f, se_emp = emp.se;
      if (!std::isfinite(at_emp)) continue;
      ++t.n1;
      t.h1 += compare_values(at_choice, at_emp, mc->sense) >= 0;
      const double gain = minimizing(mc->sense) ? at_emp - at_choice : at_choice - at_emp;
      const double paired = choice.dse;
      if (paired >= 0) {
        ++t.n3;
        t.h3 += gain > 0 && gain >= z * paired;
      } else if (se_choice >= 0 && se_emp >= 0) {
        ++t.n4;
        t.h4 += gain > 0 && gain >= z * std::hypot(se_choice, se_emp);
      }
    }
  }
  for (const auto& [k, t] : tally) {
    const auto& [family, cheap, mc] = k;
    const std::string ev = yoyo_evaluator(cheap);
    auto add = [&, &family = family, &cheap = cheap, &mc = mc](const std::string& a, const std::string& b, const std::string& claim,
                                                             int n, int h) {
      if (n == 0) return;
      ClaimResult r;
      r.family = family;
      r.problem = cheap + " -> " + mc;
      r.figure = "9-18, 9-19";
      r.a = a;
      r.b = b;
      r.claim = claim;
      r.instances = n;
      r.holds = h;
      const auto w = st::wilson_interval(h, n, o.alpha);
      r.lo = w.lo;
      r.hi = w.hi;
      S.claims.push_back(r);
    };
    add("grid[" + ev + "]", "empirical", "grid[" + ev + "] >= empirical, scored by mc", t.n1, t.h1);
    add("grid[" + ev + "]", "grid[mc]", "grid[" + ev + "] = grid[mc] (chooses the mc optimum)", t.n2, t.h2);
    add("grid[" + ev + "]", "empirical",
        "grid[" + ev + "] > empirical by >= " + show(z, "{:.3g}") + " paired se, scored by mc", t.n3, t.h3);
    add("grid[" + ev + "]", "empirical",
        "grid[" + ev + "] > empirical by >= " + show(z, "{:.3g}") + " unpaired se, scored by mc", t.n4, t.h4);
  }
}

}  // namespace

std::string instance_family(const StoredRun& r) {
  const std::string p = "generate:";
  if (r.instance_source.compare(0, p.size(), p) == 0) {
    const auto slash = r.instance_source.find('/', p.size());
    return r.instance_source.substr(p.size(), slash == std::string::npos ? std::string::npos : slash - p.size());
  }
  const std::filesystem::path f(r.instance_source);
  const std::string stem = f.stem().string();
  const auto dash = stem.rfind('-');
  if (f.extension() == ".json" && f.parent_path().filename() == "families" && dash != std::string::npos && dash > 0 &&
      dash + 1 < stem.size() &&
      std::all_of(stem.begin() + static_cast<long>(dash) + 1, stem.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
    return stem;
  return "bundled";
}

namespace {

// The valued runs by (instance hash, problem, solver), and what the tests need about each group.
struct RunValues {
  std::map<Key, std::vector<double>> values;
  std::map<std::string, std::string> name_of, family_of;          // by instance hash
  std::map<std::pair<std::string, std::string>, Sense> sense_of;   // (hash, problem)
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> group_solvers;  // (hash, problem)

  explicit RunValues(const std::vector<StoredRun>& runs) {
    for (const auto& r : runs) {
      name_of[r.instance_hash] = r.instance;
      family_of[r.instance_hash] = instance_family(r);
      if (!r.has_value || !std::isfinite(r.value)) continue;
      values[{r.instance_hash, r.problem, r.solver}].push_back(r.value);
      sense_of[{r.instance_hash, r.problem}] = r.sense;
    }
    for (const auto& [k, v] : values) group_solvers[{k.hash, k.problem}].push_back(k.solver);
  }
};

// Per (instance, problem, solver): median, bootstrap CI of the value and of the gap.
void cell_significance(const Comparison& c, const RunValues& V, const SignificanceOptions& o, Significance& S) {
  namespace st = stats;
  auto reference = [&](const std::string& inst, const std::string& problem, double& ref, Sense& sense) {
    for (const auto& g : c.groups)
      if (g.instance == inst && g.problem == problem && g.has_reference) {
        ref = g.reference;
        sense = g.sense;
        return true;
      }
    return false;
  };
  for (const auto& [k, v] : V.values) {
    CellSignificance cs;
    cs.instance = V.name_of.at(k.hash);
    cs.problem = k.problem;
    cs.solver = k.solver;
    cs.n = static_cast<int>(v.size());
    cs.deterministic = deterministic_solver(k.solver);
    cs.median = st::median(v);
    const auto ci = st::bootstrap_ci(v, o.alpha, o.bootstrap, o.seed);
    cs.ci_lo = ci.lo;
    cs.ci_hi = ci.hi;
    double ref = 0;
    Sense sense = Sense::Maximize;
    if (reference(cs.instance, k.problem, ref, sense)) {
      std::vector<double> gaps;
      for (double x : v) gaps.push_back(std::max(0.0, relative_gap(x, ref, sense)));
      cs.gap_median = st::median(gaps);
      const auto gi = st::bootstrap_ci(gaps, o.alpha, o.bootstrap, o.seed);
      cs.gap_lo = gi.lo;
      cs.gap_hi = gi.hi;
    } else {
      cs.gap_median = cs.gap_lo = cs.gap_hi = kNaN;
    }
    S.cells.push_back(cs);
  }
}

// Two solvers' values on one group: Mann-Whitney (both repeated), exact (both single runs) or the
// one-sample Wilcoxon of the repeated one against the single value.
PairTest group_pair_test(const std::string& scope, const std::string& problem, const std::string& a, const std::string& b,
                         const std::vector<double>& va, const std::vector<double>& vb, Sense sense) {
  namespace st = stats;
  PairTest t;
  t.scope = scope;
  t.problem = problem;
  t.a = a;
  t.b = b;
  t.n = static_cast<int>(va.size() + vb.size());
  const int dir = compare_values(st::median(va), st::median(vb), sense);
  t.better = dir > 0 ? t.a : dir < 0 ? t.b : "";
  if (va.size() >= 2 && vb.size() >= 2) {
    const auto r = st::mann_whitney_u(va, vb);
    t.test = "mann-whitney";
    t.statistic = r.statistic;
    t.p = r.p;
  } else if (va.size() == 1 && vb.size() == 1) {
    t.test = "deterministic";
    t.p = dir == 0 ? 1.0 : 0.0;
  } else {
    const bool a_single = va.size() == 1;
    const auto& many = a_single ? vb : va;
    const std::vector<double> fixed(many.size(), a_single ? va[0] : vb[0]);
    const auto r = st::wilcoxon_signed_rank(many, fixed);
    t.test = "wilcoxon-one-sample";
    t.statistic = r.statistic;
    t.p = r.p;
    t.n = r.n;
  }
  return t;
}

// Pairwise tests per group, Holm within the group (deterministic comparisons are exact and stay
// out of the correction).
void group_tests(const RunValues& V, const SignificanceOptions& o, Significance& S) {
  namespace st = stats;
  for (const auto& [g, solvers] : V.group_solvers) {
    const Sense sense = V.sense_of.at(g);
    std::vector<PairTest> tests;
    for (size_t i = 0; i < solvers.size(); ++i)
      for (size_t j = i + 1; j < solvers.size(); ++j)
        tests.push_back(group_pair_test(V.name_of.at(g.first), g.second, solvers[i], solvers[j],
                                        V.values.at({g.first, g.second, solvers[i]}), V.values.at({g.first, g.second, solvers[j]}),
                                        sense));
  std::vector<double> ps;
  std::vector<size_t> idx;  // deterministic comparisons are exact and stay out of the correction
  for (size_t i = 0; i < tests.size(); ++i)
    if (tests[i].test != "deterministic") {
      ps.push_back(tests[i].p);
      idx.push_back(i);
    }
  const auto adj = st::holm_adjust(ps);
  for (size_t i = 0; i < idx.size(); ++i) tests[idx[i]].p_holm = adj[i];
  for (auto& t : tests) {
    if (t.test == "deterministic") t.p_holm = t.p;
    t.significant = t.test == "deterministic" ? !t.better.empty() : t.p_holm < o.alpha && !t.better.empty();
    S.group_tests.push_back(t);
  }
  }
}

// One (family, problem): its instances (hashes) and the per-instance medians of the solvers.
struct FamilyView {
  const RunValues& V;
  std::string family, problem;
  std::set<std::string> hashes;
  Sense sense = Sense::Maximize;

  bool med(const std::string& h, const std::string& s, double& out) const {
    auto it = V.values.find({h, problem, s});
    if (it == V.values.end()) return false;
    out = stats::median(it->second);
    return true;
  }
  // The one solver spec on instance h that `want` names: the spec itself, or with `bare` the
  // only configuration of that solver name ("" when none or several ran).
  std::string spec_on(const std::string& h, const std::string& want, bool bare) const {
    if (V.values.count({h, problem, want})) return want;
    if (!bare || want.find(':') != std::string::npos) return "";
    std::string found;
    auto it = V.group_solvers.find({h, problem});
    if (it == V.group_solvers.end()) return "";
    for (const auto& s : it->second)
      if (bare_name(s) == want) {
        if (!found.empty()) return "";
        found = s;
      }
    return found;
  }
};

// The thesis's orderings (kClaims) over the family's instances where both solvers have a value.
void family_claims(const FamilyView& F, const SignificanceOptions& o, Significance& S) {
  namespace st = stats;
  const std::string& problem = F.problem;
  const auto& hashes = F.hashes;
  const Sense sense = F.sense;
  auto med = [&](const std::string& h, const std::string& s, double& out) { return F.med(h, s, out); };
  auto spec_on = [&](const std::string& h, const std::string& want, bool bare) { return F.spec_on(h, want, bare); };
  for (const auto& cl : kClaims) {
    if (bare_name(problem) != cl.problem) continue;
    ClaimResult r;
    r.family = F.family;
    r.problem = problem;
    r.figure = cl.figure;
    r.a = cl.a;
    r.b = cl.b;
    r.claim = std::string(cl.a) + " " + cl.kind + " " + cl.b;
    for (const auto& h : hashes) {
      double a, b;
      const std::string sa = spec_on(h, cl.a, cl.bare), sb = spec_on(h, cl.b, cl.bare);
      if (!sa.empty() && !sb.empty() && med(h, sa, a) && med(h, sb, b)) {
        ++r.instances;
        r.holds += claim_holds(a, b, cl.kind, sense);
      }
    }
    if (r.instances == 0) continue;
    const auto w = st::wilson_interval(r.holds, r.instances, o.alpha);
    r.lo = w.lo;
    r.hi = w.hi;
    S.claims.push_back(r);
  }
}

// Friedman + Nemenyi over the solvers with a value on every instance of the family, and the
// paired Wilcoxon tests between them with Holm.
void family_ranking(const FamilyView& F, const SignificanceOptions& o, Significance& S) {
  namespace st = stats;
  const std::string& problem = F.problem;
  const auto& hashes = F.hashes;
  const Sense sense = F.sense;
  auto med = [&](const std::string& h, const std::string& s, double& out) { return F.med(h, s, out); };
  std::set<std::string> all_solvers;
  for (const auto& h : hashes)
    if (auto it = F.V.group_solvers.find({h, problem}); it != F.V.group_solvers.end())
      for (const auto& s : it->second) all_solvers.insert(s);
  std::vector<std::string> complete;
  for (const auto& s : all_solvers) {
    bool ok = true;
    double x;
    for (const auto& h : hashes) ok = ok && med(h, s, x);
    if (ok) complete.push_back(s);
  }
  if (complete.size() < 2 || hashes.size() < 2) return;
  std::vector<std::vector<double>> data;
  for (const auto& h : hashes) {
    std::vector<double> row;
    for (const auto& s : complete) {
      double x = 0;
      med(h, s, x);
      row.push_back(x);
    }
    data.push_back(row);
  }
  const auto f = st::friedman(data, minimizing(sense));
  FamilyRanking fr;
  fr.family = F.family;
  fr.problem = problem;
  fr.solvers = complete;
  fr.mean_ranks = f.mean_ranks;
  fr.instances = f.blocks;
  fr.chi2 = f.chi2;
  fr.p = f.p;
  fr.f = f.iman_davenport_f;
  fr.p_f = f.p_f;
  fr.nemenyi_cd = st::nemenyi_cd(f.treatments, f.blocks, o.alpha);
  S.families.push_back(fr);
  std::vector<PairTest> tests;
  for (size_t i = 0; i < complete.size(); ++i)
    for (size_t j = i + 1; j < complete.size(); ++j) {
      std::vector<double> a, b;
      for (const auto& row : data) {
        a.push_back(row[i]);
        b.push_back(row[j]);
      }
      const auto r = st::wilcoxon_signed_rank(a, b);
      PairTest t;
      t.scope = F.family;
      t.problem = problem;
      t.a = complete[i];
      t.b = complete[j];
      t.test = "wilcoxon-paired";
      t.n = r.n;
      t.statistic = r.statistic;
      t.p = r.p;
      // Direction: the solver with the better mean rank.
      t.better = f.mean_ranks[i] < f.mean_ranks[j] ? t.a : f.mean_ranks[j] < f.mean_ranks[i] ? t.b : "";
      tests.push_back(t);
    }
  std::vector<double> ps;
  for (const auto& t : tests) ps.push_back(t.p);
  const auto adj = st::holm_adjust(ps);
  for (size_t i = 0; i < tests.size(); ++i) {
    tests[i].p_holm = adj[i];
    tests[i].significant = adj[i] < o.alpha && !tests[i].better.empty();
    S.family_tests.push_back(tests[i]);
  }
}

}  // namespace

Significance significance(const Comparison& c, const std::vector<StoredRun>& runs, const SignificanceOptions& o) {
  Significance S;
  S.options = o;
  const RunValues V(runs);
  cell_significance(c, V, o, S);
  group_tests(V, o, S);
  // Families: per-instance medians, Friedman + Nemenyi, paired Wilcoxon with Holm, claims.
  std::map<std::pair<std::string, std::string>, std::set<std::string>> fam_instances;  // (family, problem) -> hashes
  for (const auto& [k, v] : V.values) fam_instances[{V.family_of.at(k.hash), k.problem}].insert(k.hash);
  for (const auto& [fp, hashes] : fam_instances) {
    FamilyView F{V, fp.first, fp.second, hashes, V.sense_of.at({*hashes.begin(), fp.second})};
    family_claims(F, o, S);
    family_ranking(F, o, S);
  }
  yoyo_claims(runs, o, S);
  return S;
}

std::string format_significance_markdown(const Significance& S) {
  std::string out;
  const std::string a = show(S.options.alpha, "{:g}");
  out += "\n## Significance (alpha " + a + ")\n\n";
  int sig = 0, total = 0;
  for (const auto& t : S.group_tests)
    if (t.test != "deterministic") {
      ++total;
      sig += t.significant;
    }
  int fsig = 0;
  for (const auto& t : S.family_tests) fsig += t.significant;
  out += "Per instance: " + std::to_string(sig) + " of " + std::to_string(total) +
         " stochastic solver pairs differ significantly after Holm correction; per family: " + std::to_string(fsig) +
         " of " + std::to_string(S.family_tests.size()) + " pairs (Wilcoxon signed-rank over instances, Holm).\n\n";
  out += "### Median and bootstrap " + show(100 * (1 - S.options.alpha), "{:g}") + " % CI per cell\n\n";
  out += "| instance | problem | solver | n | median [CI] | gap median [CI] |\n|---|---|---|---:|---|---|\n";
  for (const auto& c : S.cells)
    out += "| " + md_text(c.instance) + " | " + md_text(c.problem) + " | " + md_text(c.solver) + (c.deterministic ? " (det.)" : "") + " | " + std::to_string(c.n) + " | " + show(c.median) +
           " [" + show(c.ci_lo) + ", " + show(c.ci_hi) + "] | " + pct(c.gap_median) + " [" + pct(c.gap_lo) + ", " +
           pct(c.gap_hi) + "] |\n";
  out += "\n(det.): deterministic solver, its result does not depend on the seed; suites run it once.\n";
  out += "\n### Pairwise tests per instance (significant after Holm)\n\n";
  out += "| instance | problem | better | worse | test | n | p | p (Holm) |\n|---|---|---|---|---|---:|---:|---:|\n";
  int listed = 0;
  for (const auto& t : S.group_tests)
    if (t.significant && t.test != "deterministic") {
      ++listed;
      const std::string worse = md_text(t.better == t.a ? t.b : t.a);
      out += "| " + md_text(t.scope) + " | " + md_text(t.problem) + " | " + md_text(t.better) + " | " + worse + " | " + t.test + " | " +
             std::to_string(t.n) + " | " + show(t.p, "{:.3g}") + " | " + show(t.p_holm, "{:.3g}") + " |\n";
    }
  if (listed == 0) out += "| (none) | | | | | | | |\n";
  if (!S.families.empty()) {
    out += "\n### Families: Friedman test, mean ranks (1 = best), Nemenyi critical difference\n\n";
    for (const auto& f : S.families) {
      out += "**" + md_text(f.family) + "** (" + md_text(f.problem) + ", " + std::to_string(f.instances) + " instances): chi2 = " +
             show(f.chi2, "{:.4g}") + ", p = " + show(f.p, "{:.3g}") + "; Iman-Davenport F = " + show(f.f, "{:.4g}") +
             ", p = " + show(f.p_f, "{:.3g}") + "; CD = " + show(f.nemenyi_cd, "{:.3g}") + "\n\n";
      std::vector<size_t> idx(f.solvers.size());
      for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
      std::sort(idx.begin(), idx.end(), [&](size_t x, size_t y) { return f.mean_ranks[x] < f.mean_ranks[y]; });
      out += "| solver | mean rank |\n|---|---:|\n";
      for (size_t i : idx) out += "| " + md_text(f.solvers[i]) + " | " + show(f.mean_ranks[i], "{:.3f}") + " |\n";
      out += "\n";
      std::string pairs;
      for (const auto& t : S.family_tests)
        if (t.scope == f.family && t.problem == f.problem && t.significant)
          pairs += "- " + md_text(t.better) + " better than " + md_text(t.better == t.a ? t.b : t.a) + " (Wilcoxon p = " + show(t.p, "{:.3g}") +
                   ", Holm " + show(t.p_holm, "{:.3g}") + ")\n";
      out += pairs.empty() ? "No pair differs significantly.\n\n" : pairs + "\n";
    }
  }
  if (!S.claims.empty()) {
    out += "### Robustness of the thesis's orderings (Fig. 9-13, 9-15 to 9-19)\n\n";
    out += "`>>` means at least 10 % better. Fraction of a family's instances on which the ordering holds, Wilson interval.\n\n";
    out += "| family | problem | ordering | thesis figure | holds | fraction [CI] |\n|---|---|---|---|---:|---|\n";
    for (const auto& c : S.claims)
      out += "| " + md_text(c.family) + " | " + md_text(c.problem) + " | " + md_text(c.claim) + " | " + c.figure + " | " + std::to_string(c.holds) + "/" +
             std::to_string(c.instances) + " | " + pct(static_cast<double>(c.holds) / c.instances) + " [" + pct(c.lo) +
             ", " + pct(c.hi) + "] |\n";
  }
  return out;
}

std::string format_significance_json(const Significance& S) {
  using json = nlohmann::ordered_json;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j;
  j["alpha"] = S.options.alpha;
  j["bootstrap_resamples"] = S.options.bootstrap;
  json cells = json::array();
  for (const auto& c : S.cells)
    cells.push_back({{"instance", c.instance}, {"problem", c.problem}, {"solver", c.solver}, {"n", c.n},
                     {"deterministic", c.deterministic}, {"median", num(c.median)}, {"ci", {num(c.ci_lo), num(c.ci_hi)}},
                     {"gap_median", num(c.gap_median)}, {"gap_ci", {num(c.gap_lo), num(c.gap_hi)}}});
  j["cells"] = cells;
  auto tests = [&](const std::vector<PairTest>& v) {
    json a = json::array();
    for (const auto& t : v)
      a.push_back({{"scope", t.scope}, {"problem", t.problem}, {"a", t.a}, {"b", t.b}, {"test", t.test}, {"n", t.n},
                   {"statistic", num(t.statistic)}, {"p", num(t.p)}, {"p_holm", num(t.p_holm)},
                   {"significant", t.significant}, {"better", t.better}});
    return a;
  };
  j["group_tests"] = tests(S.group_tests);
  j["family_tests"] = tests(S.family_tests);
  json fams = json::array();
  for (const auto& f : S.families)
    fams.push_back({{"family", f.family}, {"problem", f.problem}, {"instances", f.instances}, {"solvers", f.solvers},
                    {"mean_ranks", f.mean_ranks}, {"chi2", num(f.chi2)}, {"p", num(f.p)},
                    {"iman_davenport_f", num(f.f)}, {"p_f", num(f.p_f)}, {"nemenyi_cd", num(f.nemenyi_cd)}});
  j["families"] = fams;
  json claims = json::array();
  for (const auto& c : S.claims)
    claims.push_back({{"family", c.family}, {"problem", c.problem}, {"claim", c.claim}, {"figure", c.figure}, {"instances", c.instances},
                      {"holds", c.holds}, {"wilson_ci", {c.lo, c.hi}}});
  j["claims"] = claims;
  return j.dump(2);
}

}  // namespace areabench::runner
