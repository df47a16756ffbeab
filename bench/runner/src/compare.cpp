#include "areabench/runner/compare.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/runner/export.hpp"
#include "report_text.hpp"

namespace areabench::runner {

using json = nlohmann::json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool better(double a, double b, Sense sense) { return sense == Sense::Minimize ? a < b : a > b; }

bool tie(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

void mean_sd(const std::vector<double>& x, double& mean, double& sd) {
  mean = 0;
  sd = 0;
  if (x.empty()) return;
  for (double v : x) mean += v;
  mean /= x.size();
  if (x.size() < 2) return;
  double s = 0;
  for (double v : x) s += (v - mean) * (v - mean);
  sd = std::sqrt(s / (x.size() - 1));
}

// Dolan-Moré profile from ratios per (group, solver): points at each distinct finite ratio.
std::vector<Curve1D> profile(const std::vector<std::string>& solvers, const std::vector<std::map<std::string, double>>& ratios) {
  std::vector<Curve1D> out;
  const double P = static_cast<double>(ratios.size());
  for (const auto& s : solvers) {
    std::vector<double> r;
    for (const auto& g : ratios) {
      auto it = g.find(s);
      r.push_back(it == g.end() ? kInf : it->second);
    }
    std::sort(r.begin(), r.end());
    Curve1D c;
    c.solver = s;
    for (size_t i = 0; i < r.size(); ++i) {
      if (!std::isfinite(r[i])) break;
      if (i + 1 < r.size() && r[i + 1] == r[i]) continue;
      c.points.emplace_back(r[i], (i + 1) / P);
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::string pct(double f) {
  if (!std::isfinite(f)) return "-";
  return fmt::format("{:.3g}%", 100 * f);
}
std::string num(double v) {
  if (!std::isfinite(v)) return "-";
  return fmt::format("{:.6g}", v);
}
std::string num3(double v) {
  if (!std::isfinite(v)) return "-";
  return fmt::format("{:.3g}", v);
}
std::string statuses(const std::map<std::string, int>& m) {
  std::string s;
  for (const auto& [k, n] : m) s += (s.empty() ? "" : " ") + k + ":" + std::to_string(n);
  return s;
}
json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

double Curve1D::at(double x) const {
  double y = 0;
  for (const auto& [px, py] : points)
    if (px <= x) y = py;
  return y;
}

std::vector<double> ecdf_gap_targets() {
  std::vector<double> t;
  for (int k = 0; k <= 80; ++k) t.push_back(std::pow(10.0, -k / 10.0));
  t.push_back(0.0);
  return t;
}

double relative_gap(double v, double ref, Sense sense) {
  const double scale = ref != 0 ? std::abs(ref) : 1.0;
  return (sense == Sense::Minimize ? v - ref : ref - v) / scale;
}

namespace {

// Group runs by (instance hash, problem), keeping database order; members[g] are group g's runs.
std::vector<std::vector<const StoredRun*>> group_runs(const std::vector<StoredRun>& runs, Comparison& C) {
  std::vector<std::vector<const StoredRun*>> members;
  std::map<std::pair<std::string, std::string>, int> gi;
  for (const auto& r : runs) {
    auto key = std::make_pair(r.instance_hash, r.problem);
    auto it = gi.find(key);
    if (it == gi.end()) {
      it = gi.emplace(key, static_cast<int>(C.groups.size())).first;
      CompareGroup g;
      g.instance = r.instance;
      g.instance_hash = r.instance_hash;
      g.problem = r.problem;
      g.nodes = r.nodes;
      g.stages = r.stages;
      g.levels = r.levels;
      g.paths = r.paths;
      C.groups.push_back(g);
      members.emplace_back();
    }
    members[it->second].push_back(&r);
  }
  return members;
}

// The group's objective, its reference value (best_known, an optimal run, the best run) and the
// tightest proven bound any run certifies.
void set_reference(CompareGroup& G, const std::vector<const StoredRun*>& M) {
  for (const auto* r : M)
    if (!r->objective.empty()) {
      G.objective = r->objective;
      G.unit = r->unit;
      G.sense = r->sense;
      break;
    }
  double best_run = 0, best_opt = 0;
  bool any = false, any_opt = false;
  for (const auto* r : M) {
    if (!r->has_value) continue;
    if (!any || better(r->value, best_run, G.sense)) best_run = r->value, any = true;
    if (r->status == SolveStatus::Optimal && (!any_opt || better(r->value, best_opt, G.sense))) best_opt = r->value, any_opt = true;
  }
  const BestKnown* bk = M.front()->parsed ? M.front()->parsed->best_for(G.objective) : nullptr;
  if (bk) {
    G.has_reference = true;
    G.reference = bk->value;
    G.reference_source = "best_known";
  } else if (any_opt) {
    G.has_reference = true;
    G.reference = best_opt;
    G.reference_source = "optimal run";
  } else if (any) {
    G.has_reference = true;
    G.reference = best_run;
    G.reference_source = "best run";
  }
  // A run beyond the reference (e.g. continuous depths beating the graph optimum) becomes it,
  // so gaps stay >= 0.
  if (G.has_reference && any && better(best_run, G.reference, G.sense) && !tie(best_run, G.reference)) {
    G.reference = best_run;
    G.reference_source = "best run (beats the " + G.reference_source + ")";
  }

  // Proven bound: the tightest one any run certifies.
  for (const auto* r : M) {
    auto it = r->stats.find("bound");
    if (it == r->stats.end() || !std::isfinite(it->second) || r->status == SolveStatus::Error ||
        r->status == SolveStatus::Invalid || r->status == SolveStatus::Unsupported || r->env_error)
      continue;
    if (!G.has_bound || better(G.bound, it->second, G.sense)) {
      G.has_bound = true;
      G.bound = it->second;
      G.bound_source = r->solver + " (run " + std::to_string(r->id) + ")";
    }
  }
  if (G.has_bound && G.has_reference) G.reference_gap_to_bound = relative_gap(G.reference, G.bound, G.sense);
}

// Only a path that is feasible for the instance (pitch, clearance, length) can be off graph; any
// other is not marked. The group's path graph is built on the first path that needs it.
class OnGraph {
 public:
  bool operator()(const StoredRun& r) {
    try {
      check_path(*r.parsed, r.path_m);
    } catch (const std::exception&) {
      return true;
    }
    try {
      if (!graph_) graph_ = std::make_unique<PathGraph>(*r.parsed);
      graph_->nodes_of(r.path_m);
      return true;
    } catch (const InfeasibleSolution&) {
      return false;
    } catch (const std::exception&) {  // no graph for this instance (a limit): nothing to mark
      return true;
    }
  }

 private:
  std::unique_ptr<PathGraph> graph_;
};

// One solver's cell of group G from its runs R: statuses, means, gaps, objectives, best params.
CompareCell make_cell(const CompareGroup& G, const std::string& s, const std::vector<const StoredRun*>& R, OnGraph& on_graph) {
  CompareCell cell;
  cell.instance = G.instance;
  cell.problem = G.problem;
  cell.solver = s;
  std::vector<double> walls, cpus, evals, gaps;
  std::map<std::string, std::vector<double>> vals;
  std::map<std::string, std::string> units;
  std::vector<std::string> order;  // report order, primary first
  for (const auto* r : R) {
    ++cell.runs;
    ++cell.statuses[status_text(r->status, r->env_error)];
    if (!r->path_m.empty() && r->parsed && !on_graph(*r)) ++cell.off_graph;
    walls.push_back(r->wall_s);
    cpus.push_back(r->cpu_s);
    evals.push_back(static_cast<double>(r->evaluations));
    if (!r->has_value) continue;
    ++cell.with_value;
    if (G.has_reference) gaps.push_back(relative_gap(r->value, G.reference, G.sense));
    for (const auto& ov : r->objectives) {
      if (!vals.count(ov.name)) order.push_back(ov.name);
      vals[ov.name].push_back(ov.value);
      units[ov.name] = ov.unit;
    }
  }
  double sd;
  mean_sd(walls, cell.wall_mean, cell.wall_sd);
  mean_sd(cpus, cell.cpu_mean, sd);
  mean_sd(evals, cell.evals_mean, sd);
  if (!gaps.empty()) {
    mean_sd(gaps, cell.gap_mean, cell.gap_sd);
    cell.gap_best = *std::min_element(gaps.begin(), gaps.end());
  }
  for (const auto& name : order) {
    ObjectiveStat st;
    st.name = name;
    st.unit = units[name];
    st.n = static_cast<int>(vals[name].size());
    mean_sd(vals[name], st.mean, st.sd);
    cell.objectives.push_back(st);
  }
  {
    const StoredRun* best_run = nullptr;
    for (const auto* r : R)
      if (r->has_value && !r->params.empty() &&
          (!best_run || (G.sense == Sense::Minimize ? r->value < best_run->value : r->value > best_run->value)))
        best_run = r;
    if (best_run) cell.best_params = best_run->params;
  }
  return cell;
}

// Win rates: all cross pairs of runs of two solvers in one group.
void add_win_rates(const std::vector<std::string>& solvers, const std::map<std::string, std::vector<const StoredRun*>>& by_solver,
                   Sense sense, std::map<std::pair<std::string, std::string>, WinRate>& wins) {
  for (const auto& a : solvers)
    for (const auto& b : solvers) {
      if (a == b || !by_solver.count(a) || !by_solver.count(b)) continue;
      WinRate& w = wins[{a, b}];
      w.a = a;
      w.b = b;
      for (const auto* ra : by_solver.at(a))
        for (const auto* rb : by_solver.at(b)) {
          if (!ra->has_value && !rb->has_value) continue;
          // No contest: the solver does not apply, or the run could not be attempted here.
          if (ra->status == SolveStatus::Unsupported || rb->status == SolveStatus::Unsupported || ra->env_error || rb->env_error)
            continue;
          if (ra->has_value && !rb->has_value) ++w.wins;
          else if (!ra->has_value) ++w.losses;
          else if (tie(ra->value, rb->value)) ++w.ties;
          else if (better(ra->value, rb->value, sense)) ++w.wins;
          else ++w.losses;
        }
    }
}

// Hitting times (s) and evaluations to each target gap of every run of a group, for the ECDFs.
void add_hits(const CompareGroup& G, const std::vector<const StoredRun*>& M, const CompareOptions& o,
              std::map<std::string, std::vector<double>>& hits, std::map<std::string, std::vector<double>>& hits_e) {
    for (const auto* r : M) {
      if (r->status == SolveStatus::Unsupported || r->env_error) continue;
      for (double target : o.target_gaps) {
        double hit = kInf;
        if (G.has_reference) {
          for (const auto& e : r->progress)
            if (relative_gap(e.best_value, G.reference, G.sense) <= target + 1e-12) {
              hit = e.elapsed_s;
              break;
            }
          if (!std::isfinite(hit) && r->progress.empty() && r->has_value &&
              relative_gap(r->value, G.reference, G.sense) <= target + 1e-12)
            hit = r->wall_s;
        }
        hits[r->solver].push_back(hit);
      }
      // Evaluations to target: gaps of the incumbents are non-increasing, so one pass per run.
      std::vector<double> gaps;
      std::vector<double> evals;
      if (G.has_reference) {
        for (const auto& e : r->progress) {
          gaps.push_back(relative_gap(e.best_value, G.reference, G.sense));
          evals.push_back(static_cast<double>(e.evaluations));
        }
        if (r->progress.empty() && r->has_value) {
          gaps.push_back(relative_gap(r->value, G.reference, G.sense));
          evals.push_back(static_cast<double>(r->evaluations));
        }
      }
      for (double target : o.evaluation_targets) {
        double hit = kInf;
        for (size_t i = 0; i < gaps.size(); ++i)
          if (gaps[i] <= target + 1e-12) {
            hit = evals[i];
            break;
          }
        hits_e[r->solver].push_back(hit);
      }
    }
}

Curve1D ecdf_of(const std::string& s, std::vector<double>& h) {
  Curve1D c;
  c.solver = s;
  std::sort(h.begin(), h.end());
  for (size_t i = 0; i < h.size(); ++i) {
    if (!std::isfinite(h[i])) break;
    if (i + 1 < h.size() && h[i + 1] == h[i]) continue;
    c.points.emplace_back(h[i], static_cast<double>(i + 1) / h.size());
  }
  return c;
}

}  // namespace

Comparison compare(const std::vector<StoredRun>& runs, const CompareOptions& o) {
  Comparison C;
  C.options = o;
  C.runs = static_cast<int>(runs.size());
  for (const auto& r : runs)
    if (std::find(C.solvers.begin(), C.solvers.end(), r.solver) == C.solvers.end()) C.solvers.push_back(r.solver);
  const std::vector<std::vector<const StoredRun*>> members = group_runs(runs, C);

  std::vector<std::map<std::string, double>> qratio, tratio;
  std::map<std::string, std::vector<double>> hits;   // solver -> hitting times (inf: never)
  std::map<std::string, std::vector<double>> hits_e; // solver -> evaluations to hit (inf: never)
  std::map<std::pair<std::string, std::string>, WinRate> wins;
  for (size_t g = 0; g < C.groups.size(); ++g) {
    CompareGroup& G = C.groups[g];
    const auto& M = members[g];
    set_reference(G, M);
    std::map<std::string, std::vector<const StoredRun*>> by_solver;
    for (const auto* r : M) by_solver[r->solver].push_back(r);
    std::map<std::string, double> mean_value, mean_gap, mean_wall;
    OnGraph on_graph;
    for (const auto& s : C.solvers) {
      auto it = by_solver.find(s);
      if (it == by_solver.end()) continue;
      CompareCell cell = make_cell(G, s, it->second, on_graph);
      if (cell.with_value > 0) {
        std::vector<double> pv;
        for (const auto* r : it->second)
          if (r->has_value) pv.push_back(r->value);
        double sd;
        mean_sd(pv, mean_value[s], sd);
        mean_gap[s] = cell.gap_mean;
      }
      mean_wall[s] = cell.wall_mean;
      G.cells.push_back(static_cast<int>(C.cells.size()));
      C.cells.push_back(std::move(cell));
    }
    add_win_rates(C.solvers, by_solver, G.sense, wins);
    // Profiles.
    std::map<std::string, double> q, t;
    bool have_best = false;
    double mbest = 0;
    for (const auto& [s, m] : mean_value)
      if (!have_best || better(m, mbest, G.sense)) mbest = m, have_best = true;
    for (const auto& [s, m] : mean_value) q[s] = 1 + std::abs(mbest - m) / (mbest != 0 ? std::abs(mbest) : 1.0);
    double tmin = kInf;
    for (const auto& [s, gap] : mean_gap)
      if (std::isfinite(gap) && gap <= o.solved_gap) tmin = std::min(tmin, std::max(1e-6, mean_wall[s]));
    for (const auto& [s, gap] : mean_gap)
      if (std::isfinite(gap) && gap <= o.solved_gap) t[s] = std::max(1e-6, mean_wall[s]) / tmin;
    qratio.push_back(q);
    tratio.push_back(t);
    add_hits(G, M, o, hits, hits_e);
  }

  for (const auto& [k, w] : wins) C.win_rates.push_back(w);
  C.quality_profile = profile(C.solvers, qratio);
  C.time_profile = profile(C.solvers, tratio);
  for (const auto& s : C.solvers) {
    C.ecdf.push_back(ecdf_of(s, hits[s]));
    C.ecdf_evaluations.push_back(ecdf_of(s, hits_e[s]));
  }
  return C;
}

std::vector<std::string> param_names(const std::string& problem_spec) {
  if (problem_spec.rfind("yoyo_params", 0) == 0) return {"p", "gamma"};
  return {};
}

std::string format_params(const std::string& problem_spec, const std::vector<double>& params) {
  const auto names = param_names(problem_spec);
  std::string out = names.empty() ? "[" : "";
  for (size_t i = 0; i < params.size(); ++i) {
    out += (i ? ", " : "") + (i < names.size() ? names[i] + "=" : std::string()) + fmt::format("{:.6g}", params[i]);
  }
  return names.empty() ? out + "]" : out;
}

std::string format_markdown(const Comparison& C) {
  std::ostringstream md;
  md << "# areabench comparison\n\n" << C.runs << " runs, " << C.groups.size() << " (instance, problem) groups, "
     << C.solvers.size() << " solver configurations. Gap: relative to the reference value of each group "
     << "(best_known, else the best optimal run, else the best run); 0% is the reference, larger is worse.\n";
  for (const auto& G : C.groups) {
    md << "\n## " << md_text(G.instance) << " / " << md_text(G.problem) << "\n\n";
    md << "Objective `" << G.objective << "` [" << G.unit << "], " << (G.sense == Sense::Minimize ? "minimized" : "maximized")
       << "; graph " << G.nodes << " nodes, " << G.stages << " stages, " << G.levels << " levels, " << G.paths << " paths; reference "
       << (G.has_reference ? num(G.reference) + " (" + G.reference_source + ")" : std::string("none")) << ".";
    if (G.has_bound)
      md << " Proven " << (G.sense == Sense::Minimize ? "lower" : "upper") << " bound on the graph-path optimum: " << num(G.bound)
         << " (" << G.bound_source << "); the reference is within " << pct(G.reference_gap_to_bound)
         << " of it, so every gap below is at most that much smaller than the gap to the true optimum.";
    md << "\n\n";
    md << "| solver | runs | status | " << G.objective << " mean ± sd [" << G.unit << "] | gap mean ± sd | best gap | wall s mean ± sd | CPU s | evaluations |\n";
    md << "|---|---:|---|---:|---:|---:|---:|---:|---:|\n";
    for (int ci : G.cells) {
      const auto& c = C.cells[ci];
      std::string v = "-";
      if (!c.objectives.empty()) v = num(c.objectives.front().mean) + " ± " + num3(c.objectives.front().sd);
      md << "| " << md_code(c.solver) << " | " << c.runs << " | " << statuses(c.statuses)
         << (c.off_graph > 0 ? fmt::format("; {} off graph", c.off_graph) : std::string()) << " | " << v << " | "
         << (std::isfinite(c.gap_mean) ? pct(c.gap_mean) + " ± " + pct(c.gap_sd) : "-") << " | " << pct(c.gap_best) << " | "
         << num3(c.wall_mean) << " ± " << num3(c.wall_sd) << " | " << num3(c.cpu_mean) << " | " << num(c.evals_mean) << " |\n";
    }
    if (std::any_of(G.cells.begin(), G.cells.end(), [&](int ci) { return C.cells[ci].off_graph > 0; }))
      md << "\n*off graph*: runs of a continuous-depth solver whose path left the path graph (a depth between "
            "levels or a segment that is no arc); they may beat the graph optimum, and the reference is then such a "
            "run, so a graph optimum shows a gap above 0.\n";
    if (std::any_of(G.cells.begin(), G.cells.end(), [&](int ci) { return !C.cells[ci].best_params.empty(); })) {
      md << "\nChosen parameters (best run of each solver):\n\n| solver | parameters | " << G.objective << " [" << G.unit << "] |\n|---|---|---:|\n";
      for (int ci : G.cells) {
        const auto& c = C.cells[ci];
        if (c.best_params.empty()) continue;
        md << "| " << md_code(c.solver) << " | " << format_params(G.problem, c.best_params) << " | "
           << (c.objectives.empty() ? std::string("-") : num(c.objectives.front().mean)) << " |\n";
      }
    }
    // Every objective of the report (mean ± sd).
    std::vector<std::pair<std::string, std::string>> names;
    for (int ci : G.cells)
      for (const auto& o : C.cells[ci].objectives)
        if (std::find_if(names.begin(), names.end(), [&](auto& p) { return p.first == o.name; }) == names.end())
          names.emplace_back(o.name, o.unit);
    if (names.size() > 1) {
      md << "\nAll reported objectives (mean ± sd over runs with a solution):\n\n| solver |";
      for (const auto& [n, u] : names) md << " " << n << " [" << u << "] |";
      md << "\n|---|";
      for (size_t i = 0; i < names.size(); ++i) md << "---:|";
      md << "\n";
      for (int ci : G.cells) {
        const auto& c = C.cells[ci];
        if (c.objectives.empty()) continue;
        md << "| " << md_code(c.solver) << " |";
        for (const auto& [n, u] : names) {
          auto it = std::find_if(c.objectives.begin(), c.objectives.end(), [&](auto& o) { return o.name == n; });
          md << " " << (it == c.objectives.end() ? std::string("-") : num(it->mean) + " ± " + num3(it->sd)) << " |";
        }
        md << "\n";
      }
    }
  }
  if (C.solvers.size() > 1) {
    md << "\n## Pairwise win rates\n\nRow solver against column solver: share of run pairs on the same (instance, problem) "
          "that the row wins (ties count one half).\n\n| |";
    for (const auto& s : C.solvers) md << " " << md_code(s) << " |";
    md << "\n|---|";
    for (size_t i = 0; i < C.solvers.size(); ++i) md << "---:|";
    md << "\n";
    for (const auto& a : C.solvers) {
      md << "| " << md_code(a) << " |";
      for (const auto& b : C.solvers) {
        auto it = std::find_if(C.win_rates.begin(), C.win_rates.end(), [&](const WinRate& w) { return w.a == a && w.b == b; });
        md << " " << (a == b || it == C.win_rates.end() ? std::string("") : pct(it->rate())) << " |";
      }
      md << "\n";
    }
  }
  auto prof = [&](const char* title, const std::vector<Curve1D>& P, const std::vector<double>& taus, const char* note) {
    md << "\n## " << title << "\n\n" << note << "\n\n| solver |";
    for (double t : taus) md << " τ = " << num(t) << " |";
    md << "\n|---|";
    for (size_t i = 0; i < taus.size(); ++i) md << "---:|";
    md << "\n";
    for (const auto& c : P) {
      md << "| " << md_code(c.solver) << " |";
      for (double t : taus) md << " " << num3(c.at(t)) << " |";
      md << "\n";
    }
  };
  prof("Performance profile: solution quality", C.quality_profile, {1.0, 1.001, 1.01, 1.1, 1.5, 2.0},
       "Share of groups on which the solver's mean objective is within a factor τ of the best solver's "
       "(ratio 1 + |best − mean| / |best|).");
  const std::string note = fmt::format(
      "Share of groups the solver solves (mean gap ≤ {}) within τ times the fastest solving solver's mean wall time.",
      pct(C.options.solved_gap));
  prof("Performance profile: wall time", C.time_profile, {1.0, 2.0, 5.0, 10.0, 100.0, 1000.0}, note.c_str());
  std::string targets;
  for (double g : C.options.target_gaps) targets += (targets.empty() ? "" : ", ") + pct(g);
  md << "\n## ECDF of runtime to reach target gaps\n\nShare of (run, target) pairs reached by time t; targets " << targets
     << " (from the anytime progress table).\n\n| solver | t = 1 ms | 10 ms | 100 ms | 1 s | 10 s | 100 s |\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& c : C.ecdf) {
    md << "| " << md_code(c.solver) << " |";
    for (double t : {1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0}) md << " " << num3(c.at(t)) << " |";
    md << "\n";
  }
  md << "\n## ECDF of evaluations to reach target gaps\n\nShare of (run, target) pairs reached within e objective "
        "evaluations; "
     << C.options.evaluation_targets.size() << " log-spaced target gaps"
     << (C.options.evaluation_targets.empty() ? std::string()
                                               : " from " + pct(C.options.evaluation_targets.front()) + " down to " +
                                                     pct(C.options.evaluation_targets.back()))
     << " (COCO's runtime to target).\n\n| solver | e = 10 | 100 | 1e3 | 1e4 | 1e5 | 1e6 |\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& c : C.ecdf_evaluations) {
    md << "| " << md_code(c.solver) << " |";
    for (double e : {1e1, 1e2, 1e3, 1e4, 1e5, 1e6}) md << " " << num3(c.at(e)) << " |";
    md << "\n";
  }
  return md.str();
}

std::string format_csv(const Comparison& C) {
  std::ostringstream out;
  out << "instance,problem,solver,runs,runs_with_value,statuses,reference,reference_source,objective,unit,n,mean,sd,"
         "gap_mean,gap_sd,gap_best,wall_s_mean,wall_s_sd,cpu_s_mean,evaluations_mean\n";
  for (const auto& G : C.groups)
    for (int ci : G.cells) {
      const auto& c = C.cells[ci];
      auto row = [&](const ObjectiveStat* o) {
        out << csv_field(c.instance) << "," << csv_field(c.problem) << "," << csv_field(c.solver) << "," << c.runs << ","
            << c.with_value << "," << csv_field(statuses(c.statuses)) << "," << (G.has_reference ? full_precision(G.reference) : "") << ","
            << csv_field(G.reference_source) << "," << (o ? csv_field(o->name) : "") << "," << (o ? csv_field(o->unit) : "") << ","
            << (o ? o->n : 0) << "," << (o ? full_precision(o->mean) : "") << "," << (o ? full_precision(o->sd) : "") << ","
            << (std::isfinite(c.gap_mean) ? full_precision(c.gap_mean) : "") << "," << (std::isfinite(c.gap_mean) ? full_precision(c.gap_sd) : "") << ","
            << (std::isfinite(c.gap_best) ? full_precision(c.gap_best) : "") << "," << full_precision(c.wall_mean) << "," << full_precision(c.wall_sd) << ","
            << full_precision(c.cpu_mean) << "," << full_precision(c.evals_mean) << "\n";
      };
      if (c.objectives.empty()) row(nullptr);
      for (const auto& o : c.objectives) row(&o);
    }
  return out.str();
}

std::string format_json(const Comparison& C) {
  json j;
  j["runs"] = C.runs;
  j["solvers"] = C.solvers;
  j["solved_gap"] = C.options.solved_gap;
  j["target_gaps"] = C.options.target_gaps;
  j["groups"] = json::array();
  for (const auto& G : C.groups) {
    json g = {{"instance", G.instance}, {"problem", G.problem}, {"objective", G.objective}, {"unit", G.unit},
              {"sense", to_string(G.sense)}, {"reference", G.has_reference ? json(G.reference) : json(nullptr)},
              {"reference_source", G.reference_source}, {"nodes", G.nodes}, {"stages", G.stages}, {"levels", G.levels},
              {"paths", G.paths}, {"solvers", json::array()}};
    if (G.has_bound) {
      g["bound"] = G.bound;
      g["bound_source"] = G.bound_source;
      g["reference_gap_to_bound"] = jnum(G.reference_gap_to_bound);
    }
    for (int ci : G.cells) {
      const auto& c = C.cells[ci];
      json objs = json::array();
      for (const auto& o : c.objectives)
        objs.push_back({{"name", o.name}, {"unit", o.unit}, {"n", o.n}, {"mean", jnum(o.mean)}, {"sd", jnum(o.sd)}});
      g["solvers"].push_back({{"solver", c.solver}, {"runs", c.runs}, {"runs_with_value", c.with_value},
                              {"statuses", c.statuses}, {"off_graph_runs", c.off_graph}, {"objectives", objs}, {"gap_mean", jnum(c.gap_mean)},
                              {"gap_sd", jnum(c.gap_sd)}, {"gap_best", jnum(c.gap_best)}, {"wall_s_mean", jnum(c.wall_mean)},
                              {"wall_s_sd", jnum(c.wall_sd)}, {"cpu_s_mean", jnum(c.cpu_mean)},
                              {"evaluations_mean", jnum(c.evals_mean)}});
      if (!c.best_params.empty()) {
        const auto names = param_names(G.problem);
        json bp = json::object();
        for (size_t i = 0; i < c.best_params.size(); ++i) {
          std::string key = "x";
          key += std::to_string(i);  // not "x" + to_string(i): a GCC 12 -Wrestrict false positive
          bp[i < names.size() ? names[i] : key] = jnum(c.best_params[i]);
        }
        g["solvers"].back()["best_params"] = bp;
      }
    }
    j["groups"].push_back(g);
  }
  j["win_rates"] = json::array();
  for (const auto& w : C.win_rates)
    j["win_rates"].push_back({{"a", w.a}, {"b", w.b}, {"wins", w.wins}, {"losses", w.losses}, {"ties", w.ties},
                              {"rate", jnum(w.rate())}});
  auto curves = [](const std::vector<Curve1D>& P) {
    json a = json::array();
    for (const auto& c : P) {
      json pts = json::array();
      for (const auto& [x, y] : c.points) pts.push_back({x, y});
      a.push_back({{"solver", c.solver}, {"points", pts}});
    }
    return a;
  };
  j["quality_profile"] = curves(C.quality_profile);
  j["time_profile"] = curves(C.time_profile);
  j["ecdf"] = curves(C.ecdf);
  j["ecdf_evaluation_targets"] = C.options.evaluation_targets;
  j["ecdf_evaluations"] = curves(C.ecdf_evaluations);
  return j.dump(2);
}

}  // namespace areabench::runner
