// Adaptive-routing part of `areabench report` (issue 10): per instance with adaptive_routing runs,
// the thesis Fig. 9-15 / 9-17 bar chart (predetermined, yoyo, look-back = the static rule with
// that base path, the routing policies, the oracle) with ±1 SE error bars, the candidate tree
// over the prior σ map, and the per-test-truth choices. Everything plotted comes from the runs'
// objectives (routing_mc_tl.*, recomputed by the problem) and the policy the run stored
// (solution JSON: candidates and meta.evaluation). After them, one "where adaptivity pays" table
// over every (instance, problem) point (issue 26).
#include "report_routing.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "areabench/instance.hpp"
#include "gnuplot_run.hpp"
#include "report_data.hpp"
#include "report_text.hpp"

namespace areabench::runner {

namespace {

using json = nlohmann::json;

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

double objective(const StoredRun& r, const std::string& name, bool* found = nullptr) {
  for (const auto& o : r.objectives)
    if (o.name == name) {
      if (found) *found = true;
      return o.value;
    }
  if (found) *found = false;
  return std::nan("");
}

// Bar position of a solver spec (canonical "name:key=value,..."): the thesis order
// predetermined, yoyo, base path (static rules by their base), the policies, the oracle.
int rank(const std::string& solver) {
  const std::string name = solver.substr(0, solver.find(':'));
  if (name == "static") {
    if (solver.find("base=predetermined") != std::string::npos) return 0;
    if (solver.find("base=yoyo") != std::string::npos) return 1;
    return 2;
  }
  return name == "oracle" ? 4 : 3;
}

std::string label(const std::string& solver) {
  switch (rank(solver)) {
    case 0: return "predetermined";
    case 1: return "yoyo";
    case 2: return solver == "static" ? "base path (static)" : "base path (" + solver + ")";
    default: return solver;
  }
}

std::string slug(const std::string& s) { return file_slug(s, '-'); }

// The policy object of a stored solution ({"policy": {...}}), or null.
json policy_of(const StoredRun& r) {
  const std::string& text = r.solution_json;
  if (text.empty()) return nullptr;
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.contains("policy") || !j["policy"].is_object()) return nullptr;
  return j["policy"];
}

// Table numbers: 4 significant digits, but plain integers for the 10^4..10^9 of dB²·m² costs.
std::string num(double v, const char* f = nullptr) {
  if (!std::isfinite(v)) return "-";
  if (!f) f = std::abs(v) >= 1e4 && std::abs(v) < 1e9 ? "%.0f" : "%.4g";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Which seed stream produced the figures (issue 26: meta.streams of the stored policies).
std::string streams_paragraph(const std::vector<const StoredRun*>& M) {
  const json pol = policy_of(*M.front());
  if (pol.is_null() || !pol.contains("meta") || !pol["meta"].contains("streams"))
    return "<p>Streams: the legacy single stream (test truths 0.., training 1000000.., validation 2000000..).</p>\n";
  const json& st = pol["meta"]["streams"];
  std::ostringstream h;
  h << "<p>Streams (" << html_escape(st.value("seeding", "?")) << "): every figure below is from the <b>test</b> stream (key "
    << st["test"].value("key", 0ull) << "), used for nothing else; training and every choice (kernel width, k, base path) "
    << "from the train / validation streams (key " << st["train"].value("key", 0ull) << ").</p>\n";
  return h.str();
}

// Trained rules whose width / k choice left them static or uniform say so (issue 26).
std::string adaptivity_paragraph(const std::vector<std::string>& order, std::map<std::string, const StoredRun*>& first) {
  std::ostringstream h;
  for (const auto& s : order) {
    const json pol = policy_of(*first[s]);
    if (pol.is_null() || !pol.contains("meta") || !pol["meta"].contains("training") ||
        !pol["meta"]["training"].contains("adaptivity"))
      continue;
    h << "<p>" << html_escape(s) << ": " << html_escape(pol["meta"]["training"]["adaptivity"].value("note", "")) << ".</p>\n";
  }
  return h.str();
}

// Per-test-truth terminal cost of a run's rule, keyed by truth id (meta.evaluation of the stored
// policy); empty when the run stored none.
std::map<int, double> per_truth(const StoredRun& r, const char* field = "policy_cost") {
  std::map<int, double> out;
  const json pol = policy_of(r);
  if (pol.is_null() || !pol.contains("meta") || !pol["meta"].contains("evaluation")) return out;
  const json& ev = pol["meta"]["evaluation"];
  if (!ev.contains("test_truths") || !ev.contains(field)) return out;
  const auto ids = ev["test_truths"].get<std::vector<int>>();
  const auto c = ev[field].get<std::vector<double>>();
  for (size_t i = 0; i < ids.size() && i < c.size(); ++i) out[ids[i]] = c[i];
  return out;
}

// The terminal cost the runs were scored with (meta.terminal_cost.kind of a stored policy;
// problems/routing/README.md): "mc_tl" when no run says otherwise.
std::string terminal_cost_of(const std::vector<const StoredRun*>& runs) {
  for (const auto* r : runs) {
    const json pol = policy_of(*r);
    if (!pol.is_null() && pol.contains("meta") && pol["meta"].contains("terminal_cost") &&
        pol["meta"]["terminal_cost"].contains("kind") && pol["meta"]["terminal_cost"]["kind"].is_string())
      return pol["meta"]["terminal_cost"]["kind"].get<std::string>();
  }
  return "mc_tl";
}

bool adaptive_rule(const std::string& solver) {
  const std::string name = solver.substr(0, solver.find(':'));
  return name != "static" && name != "oracle";
}

}  // namespace

std::vector<AdaptivityPoint> adaptivity_points(const std::vector<StoredRun>& runs) {
  std::map<std::string, std::vector<const StoredRun*>> groups;
  std::vector<std::string> order;  // first appearance
  for (const auto& r : runs)
    if (r.problem.rfind("adaptive_routing", 0) == 0 && r.has_value) {
      const std::string key = r.instance_hash + "|" + r.problem;
      if (!groups.count(key)) order.push_back(key);
      groups[key].push_back(&r);
    }
  std::vector<AdaptivityPoint> out;
  for (const auto& key : order) {
    const auto& M = groups[key];
    AdaptivityPoint pt;
    pt.instance = M.front()->instance;
    pt.problem = M.front()->problem;
    pt.unit = M.front()->unit;
    const StoredRun* best = nullptr;
    const StoredRun* best_val = nullptr;  // smallest validation score
    bool all_val = true;                  // every adaptive rule has one
    double val_truths = 0;
    for (const auto* r : M) {
      bool f1 = false, f2 = false;
      const double d = objective(*r, "routing_mc_tl.diff_vs_best_static", &f1);
      const double se = objective(*r, "routing_mc_tl.diff_vs_best_static_se", &f2);
      if (!f1 || !f2) continue;
      if (r->solver.rfind("oracle", 0) == 0) {
        pt.oracle_gain = d;
        pt.oracle_gain_se = se;
        continue;
      }
      if (!adaptive_rule(r->solver)) continue;
      ++pt.adaptive_rules;
      if (!best || r->value < best->value) best = r;
      bool fv = false;
      const double v = objective(*r, "routing_mc_tl.validation_policy", &fv);
      if (!fv || !std::isfinite(v)) {
        all_val = false;
        continue;
      }
      if (!best_val || v < objective(*best_val, "routing_mc_tl.validation_policy")) best_val = r;
      val_truths = objective(*r, "routing_mc_tl.validation_truths");
    }
    if (!best) continue;
    if (all_val && best_val) {
      best = best_val;
      pt.chosen_on = "validation (" + std::to_string(static_cast<int>(val_truths)) + " truths)";
    } else {
      pt.chosen_on = "test (no validation score stored)";
    }
    pt.best_rule = best->solver;
    pt.gain = objective(*best, "routing_mc_tl.diff_vs_best_static");
    pt.gain_se = objective(*best, "routing_mc_tl.diff_vs_best_static_se");
    pt.best_static = objective(*best, "routing_mc_tl.best_static");
    pt.best_static_candidate = static_cast<int>(objective(*best, "routing_mc_tl.best_static_candidate"));
    pt.test_truths = static_cast<int>(objective(*best, "routing_mc_tl.test_truths"));
    const json pol = policy_of(*best);
    if (!pol.is_null() && pol.contains("meta") && pol["meta"].contains("streams")) {
      const json& st = pol["meta"]["streams"];
      pt.stream = "test (" + st.value("seeding", std::string("?")) + ", key " + std::to_string(st["test"].value("key", 0ull)) + ")";
    } else {
      pt.stream = "test (legacy single stream, truths 0..)";
    }
    out.push_back(std::move(pt));
  }
  return out;
}

namespace {

// "Where adaptivity pays" (issue 26): one row per family point (instance x adaptive_routing
// problem spec, e.g. a regime_scale walk or the members of routing-family.json).
ReportSection adaptivity_section(const std::vector<AdaptivityPoint>& pts, ReportContext& ctx) {
  ReportSection sec;
  sec.id = "routing-where-adaptivity-pays";
  sec.title = "Adaptive routing: where adaptivity pays";
  const std::string intro =
      "Per family point (instance x problem spec): the gain of the best adaptive policy (the rule with the smallest validation "
      "score routing_mc_tl.validation_policy among every rule but static and oracle, so the test truths only judge it; when a "
      "run stored no validation score, the smallest test mean, optimistic when several rules ran: the last column says which "
      "stream chose) over the best static path (the best single candidate of the tree in hindsight on the same test truths: a bound that flatters the "
      "static side), paired per truth: mean ± SE, 95 % CI (± 1.96 SE), z. Negative: adaptivity pays. \"significant\": |z| > 3. "
      "The oracle row is the room no flyable policy can exceed.";
  std::ostringstream h, md, dat;
  json gain_pts = json::array(), gain_err = json::array(), gain_labels = json::array(), oracle_pts = json::array();
  h << "<p>" << html_escape(intro) << "</p>\n<table><tr><th>point</th><th>instance, problem</th><th>best adaptive rule (of n)</th>"
       "<th>best static (cand.)</th><th>gain ± SE [95 % CI]</th><th>z</th><th>significant</th><th>oracle − best static</th>"
       "<th>stream (test truths)</th><th>rule chosen on</th></tr>\n";
  md << intro << "\n\n| point | instance, problem | best adaptive rule (of n) | best static (cand.) | gain ± SE [95 % CI] | z | "
        "significant | oracle − best static | stream (test truths) | rule chosen on |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto& p = pts[i];
    const double z = p.gain_se > 0 ? p.gain / p.gain_se : 0.0;
    const std::string sig = p.gain_se > 0 && std::abs(z) > 3 ? (z < 0 ? "yes, pays" : "yes, worse") : "no";
    const std::string gain = num(p.gain) + " ± " + num(p.gain_se) + " [" + num(p.gain - 1.96 * p.gain_se) + ", " +
                             num(p.gain + 1.96 * p.gain_se) + "]";
    const std::string orc = std::isfinite(p.oracle_gain) ? num(p.oracle_gain) + " ± " + num(p.oracle_gain_se) : "-";
    const std::string rule = p.best_rule + " (of " + std::to_string(p.adaptive_rules) + ")";
    const std::string bs = num(p.best_static) + " (c" + std::to_string(p.best_static_candidate) + ")";
    const std::string stream = p.stream + " (" + std::to_string(p.test_truths) + ")";
    // Problem specs break at their commas (a long spec must not widen the page).
    std::string spec = html_escape(p.problem);
    for (size_t at = spec.find(','); at != std::string::npos; at = spec.find(',', at + 1)) spec.insert(at + 1, "<wbr>");
    h << "<tr><td>" << i + 1 << "</td><td>" << html_escape(p.instance) << "<br><code>" << spec << "</code></td><td><code>"
      << html_escape(rule) << "</code></td><td>" << bs << "</td><td>" << gain << "</td><td>" << num(z, "%.2f") << "</td><td>" << sig
      << "</td><td>" << orc << "</td><td>" << html_escape(stream) << "</td><td>" << html_escape(p.chosen_on) << "</td></tr>\n";
    md << "| " << i + 1 << " | " << p.instance << ", `" << p.problem << "` | `" << rule << "` | " << bs << " | " << gain << " | "
       << num(z, "%.2f") << " | " << sig << " | " << orc << " | " << stream << " | " << p.chosen_on << " |\n";
    dat << i + 1 << " " << p.gain << " " << 1.96 * p.gain_se << " " << (std::isfinite(p.oracle_gain) ? p.oracle_gain : 0.0) << "\n";
    gain_pts.push_back({static_cast<double>(i + 1), p.gain});
    gain_err.push_back(finite_or_null(1.96 * p.gain_se));
    gain_labels.push_back(rule + ", z " + num(z, "%.2f"));
    if (std::isfinite(p.oracle_gain)) oracle_pts.push_back({static_cast<double>(i + 1), p.oracle_gain});
  }
  h << "</table>\n";
  sec.html = h.str();
  sec.markdown = md.str();
  const std::string f = ctx.plotter.data("routing-where-adaptivity-pays.dat", dat.str());
  std::ostringstream b;
  b << "set xlabel 'family point (table row)'\nset ylabel 'best adaptive − best static (" << pts.front().unit
    << ")'\nset grid\nset xtics 1\nset xrange [0.5:" << pts.size() + 0.5 << "]\nset key outside right top\n"
    << "set title 'Gain of the best adaptive policy over the best static path, test stream, 95 % CI (below 0: adaptivity pays)'\n"
    << "plot '" << f << "' u 1:2:3 w yerrorbars pt 7 lc rgb '#4686fb' title 'best adaptive − best static', '' u 1:4 w points pt 6 "
    << "lc rgb '#7a0403' title 'oracle − best static', 0 w lines lc rgb '#000000' notitle\n";
  ctx.plotter.render(sec.id, 900, 420, b.str());
  const std::string cap =
      "Per family point, the paired gain of the best adaptive policy over the best static path in hindsight on the test truths, "
      "with its 95 % confidence interval; circles: the oracle's room.";
  sec.figures.push_back({sec.id, "Where adaptivity pays", cap});
  const double n = static_cast<double>(pts.size());
  json series = json::array();
  series.push_back({{"name", "best adaptive − best static"}, {"color", "#4686fb"}, {"type", "points"}, {"size", 10},
                    {"points", gain_pts}, {"labels", gain_labels}, {"errors", gain_err}, {"error_name", "95 % CI"}});
  if (!oracle_pts.empty())
    series.push_back({{"name", "oracle − best static"}, {"color", "#7a0403"}, {"type", "points"}, {"symbol", "emptyCircle"},
                      {"size", 11}, {"points", oracle_pts}});
  series.push_back({{"name", "0 (no gain)"}, {"color", "#000000"}, {"type", "line"}, {"width", 1},
                    {"points", json::array({{0.0, 0.0}, {n + 1, 0.0}})}});
  sec.charts.push_back({{"kind", "plane"}, {"title", "Where adaptivity pays: best adaptive − best static, test stream (below 0: pays)"},
                        {"caption", cap}, {"height", 420},
                        {"x", {{"name", "family point (table row)"}, {"min", 0}, {"max", n + 1}, {"interval", 1}}},
                        {"y", {{"name", "best adaptive − best static (" + typeset_unit(pts.front().unit) + ")"}}},
                        {"series", series}});
  return sec;
}

// One (instance, adaptive_routing spec) group: its runs, one per solver in the thesis order.
struct RoutingGroup {
  std::vector<const StoredRun*> runs;
  std::string inst_name, qname, base, unit;  // qname: inside gnuplot's "..." noenhanced
  bool relin = false;                        // terminal cost relin_tl (else mc_tl)
  std::map<std::string, const StoredRun*> first;  // solver -> its first run
  std::vector<std::string> order;                 // solvers: predetermined, yoyo, base, policies, oracle
  const StoredRun* trained = nullptr;             // the first kernel_q / knn run: its policy draws the tree

  RoutingGroup(const std::string& key, std::vector<const StoredRun*> M) : runs(std::move(M)) {
    inst_name = runs.front()->instance;
    qname = gnuplot_plain_quote(inst_name);
    base = "routing-" + slug(inst_name) + "-" + key.substr(0, 8) + "-" + slug(runs.front()->problem);
    unit = runs.front()->unit;
    relin = terminal_cost_of(runs) == "relin_tl";
    for (const auto* r : runs)
      if (!first.count(r->solver)) first[r->solver] = r;
    for (const auto& [s, r] : first) order.push_back(s);
    std::stable_sort(order.begin(), order.end(), [](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
    for (const auto& s : order)
      if (!trained && (s.rfind("kernel_q", 0) == 0 || s.rfind("knn", 0) == 0)) trained = first.at(s);
  }
};

// Paired mean ± SE of per-truth differences, or {"-", "-"} with fewer than two pairs.
std::pair<std::string, std::string> paired_difference(const std::map<int, double>& mine, const std::map<int, double>& ref) {
  std::vector<double> dv;
  for (const auto& [t, c] : mine)
    if (ref.count(t)) dv.push_back(c - ref.at(t));
  if (dv.size() < 2) return {"-", "-"};
  double m = 0, ss = 0;
  for (double x : dv) m += x;
  m /= static_cast<double>(dv.size());
  for (double x : dv) ss += (x - m) * (x - m);
  const double se = std::sqrt(ss / static_cast<double>(dv.size() - 1) / static_cast<double>(dv.size()));
  return {num(m) + " ± " + num(se), se > 0 ? num(m / se, "%.2f") : "-"};
}

// Table: every rule against the base path, paired by test truth (the runs share truths, noise and
// realization streams, so per-truth differences are common-random-number pairs).
std::string rules_table(RoutingGroup& G) {
  std::map<int, double> ref;
  if (G.trained) ref = per_truth(*G.trained, "base_cost");
  for (const auto& sname : G.order)
    if (ref.empty() && rank(sname) == 2) ref = per_truth(*G.first.at(sname));
  std::ostringstream h;
  h << "<p>Mean terminal cost over the test truths (" << html_escape(typeset_unit(G.unit))
    << "), ± 1 SE; the paired difference to the base path (the static rule with the default base) over the same "
       "test truths, ± its SE, and z = difference / SE (negative: better than the base path).</p>\n"
    << streams_paragraph(G.runs) << adaptivity_paragraph(G.order, G.first)
    << "<table><tr><th>rule</th><th>mean ± SE</th><th>paired − base path ± SE</th><th>z</th><th>left the base path</th>"
       "<th>oracle gap closed</th></tr>\n";
  for (const auto& sname : G.order) {
    const StoredRun& r = *G.first.at(sname);
    const auto [diff, z] = paired_difference(per_truth(r), ref);
    const bool policy = sname.rfind("kernel_q", 0) == 0 || sname.rfind("knn", 0) == 0;
    h << "<tr><td>" << html_escape(label(sname)) << "</td><td>" << num(r.value) << " ± "
      << num(objective(r, "routing_mc_tl.policy_se")) << "</td><td>" << diff << "</td><td>" << z << "</td><td>"
      << (policy ? num(100 * objective(r, "routing_mc_tl.left_base_fraction"), "%.0f") + " %" : std::string("-"))
      << "</td><td>" << (policy ? num(100 * objective(r, "routing_mc_tl.oracle_gap_closed"), "%.0f") + " %" : std::string("-"))
      << "</td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

// Fig. 9-15 / 9-17: one bar per rule (its first run), mean terminal cost ± 1 SE.
void bars_chart_and_figure(const RoutingGroup& G, ReportContext& ctx, ReportSection& sec) {
  std::ostringstream d;
  json bars = json::array();
  for (const auto& s : G.order) {
    const StoredRun& r = *G.first.at(s);
    const double se = objective(r, "routing_mc_tl.policy_se");
    d << '"' << gnuplot_plain_quote(label(s)) << "\" " << r.value << " " << se << "\n";
    bars.push_back({{"name", label(s)}, {"solver", s}, {"value", finite_or_null(r.value)}, {"error", finite_or_null(se)}});
  }
  if (G.order.empty()) return;
  const std::string f = ctx.plotter.data(G.base + "-bars.dat", d.str());
  std::ostringstream b;
  b << "set style fill solid 0.8 border -1\nset boxwidth 0.7\nset xtics rotate by -25 left noenhanced\n";
  b << "set ylabel 'mean posterior tr{var(TLr) W} (" << G.unit << ")'\nset grid ytics\nset yrange [0:*]\nset offsets 0.5,0.5,0,0\n";
  b << "set title \"" << G.qname << (G.relin ? ": re-linearised TL" : ": MC")
    << " terminal cost on the test truths, mean ± 1 SE (lower is better)\" noenhanced\n";
  b << "plot '" << f << "' u 0:2:(0.7) w boxes lc rgb '#4686fb' notitle, '' u 0:2:3:xtic(1) w yerrorbars lc rgb '#000000' pt 0 lw 1.5 title '± 1 SE'\n";
  ctx.plotter.render(G.base + "-bars", 900, 520, b.str());
  const std::string cap = std::string(G.relin ? "Mean posterior TLr variance re-linearised at each truth's posterior mean (relin_tl)"
                                              : "Mean Monte-Carlo posterior TLr variance (Eq. 6.4)") +
                          " over the held-out test truths, ± 1 standard error, all "
                          "on the same truths, noise and realization streams (common random numbers). predetermined / yoyo / base "
                          "path: the static rule with that path; the routing policies; the oracle (best candidate in hindsight per "
                          "truth).";
  sec.figures.push_back({G.base + "-bars", "Fig. 9-15 / 9-17 style comparison", cap});
  sec.charts.push_back({{"kind", "bars"},
                        {"title", G.inst_name + (G.relin ? ": re-linearised TL" : ": MC") + " terminal cost on the test truths (lower is better)"},
                        {"caption", cap}, {"height", 460},
                        {"y", {{"name", "mean posterior tr{var(TLr) W}"}, {"unit", G.unit}}}, {"error_name", "± 1 SE"},
                        {"bars", bars}});
}

// The candidate tree over the prior σ map; line width = how often the trained rule flew each
// candidate on the test truths (use[c] of `flights`).
void tree_chart_and_figure(const RoutingGroup& G, const Instance& inst, const std::vector<std::vector<double>>& cands, double dr,
                           const std::vector<int>& use, size_t flights, ReportContext& ctx, ReportSection& sec) {
  const Field2D& S = inst.svp.sigma_m_s;
  std::ostringstream sg;
  json cells = json::array(), tree = json::array();
  auto halves = [](const std::vector<double>& x, size_t i, double one) {
    return x.size() > 1 ? std::pair{half_width(x, i, true), half_width(x, i, false)} : std::pair{one, one};
  };
  for (int ir = 0; ir < S.r.size(); ++ir)
    for (int iz = 0; iz < S.z.size(); ++iz) {
      if (S.z.x[iz] > inst.section.seabed_depth(S.r.x[ir])) continue;
      sg << S.r.x[ir] << " " << S.z.x[iz] << " " << S.v(ir, iz) << "\n";
      const auto i = static_cast<size_t>(ir), k = static_cast<size_t>(iz);
      const auto [r0, r1] = halves(S.r.x, i, 50.0);
      const auto [z0, z1] = halves(S.z.x, k, 1.0);
      cells.push_back({S.r.x[i] - r0, S.r.x[i] + r1, S.z.x[k] - z0, S.z.x[k] + z1, S.v(ir, iz)});
    }
  const double zlo = std::min(S.z.x.back(), inst.auv.depth_max_m + 20);
  const std::string sf = ctx.plotter.data(G.base + "-sigma.dat", sg.str());
  std::ostringstream b;
  b << "set palette defined (0 '#30123b', 1 '#4686fb', 2 '#1be5b5', 3 '#a4fc3c', 4 '#fbb938', 5 '#e4460a', 6 '#7a0403')\n";
  b << "set xrange [0:" << inst.section.max_range_m << "]\nset yrange [" << zlo
    << ":0]\nset xlabel 'range r (m)'\nset ylabel 'depth z (m)'\nset cblabel 'prior σ (m/s)'\n";
  b << "set title \"" << G.qname << ": candidate tree (black: base path; width: how often the policy flew it)\" noenhanced\n";
  b << "set key outside right top noenhanced\n";
  b << "plot '" << sf << "' u 1:2:3 w points pt 5 ps 2.2 lc palette notitle";
  for (size_t c = 0; c < cands.size(); ++c) {
    std::ostringstream pd;
    json line = json::array();
    for (size_t k = 0; k < cands[c].size(); ++k) {
      pd << k * dr << " " << cands[c][k] << "\n";
      line.push_back({static_cast<double>(k) * dr, cands[c][k]});
    }
    const std::string pf = ctx.plotter.data(G.base + "-cand" + std::to_string(c) + ".dat", pd.str());
    const double width = 1.5 + 6.0 * use[c] / static_cast<double>(std::max<size_t>(1, flights));
    const char* colour = c == 0 ? "#000000" : "#e4460a";
    tree.push_back({{"name", "candidate " + std::to_string(c) + (c == 0 ? " (base)" : "") + ", flown " + std::to_string(use[c]) + "x"},
                    {"type", "line"}, {"color", colour}, {"width", width}, {"symbols", true}, {"size", 5}, {"points", line}});
    b << ", '" << pf << "' u 1:2 w linespoints lw " << width << " pt 7 ps 0.6 lc rgb '" << colour << "' title 'candidate " << c
      << " (" << use[c] << "x)'";
  }
  b << "\n";
  ctx.plotter.render(G.base + "-tree", 1100, 480, b.str());
  const std::string cap = "Base path (black) and branches (Fig. 7-15) over the prior σ of the SVP; the line width grows with the "
                          "number of test truths on which " + G.trained->solver + " flew that candidate.";
  sec.figures.push_back({G.base + "-tree", "Candidate tree over the prior σ", cap});
  sec.charts.push_back({{"kind", "plane"}, {"title", G.inst_name + ": candidate tree over the prior σ"}, {"caption", cap}, {"height", 440},
                        {"x", {{"name", "range r (m)"}, {"min", 0}, {"max", inst.section.max_range_m}}},
                        {"y", {{"name", "depth z (m)"}, {"inverse", true}, {"min", 0}, {"max", zlo}}},
                        {"value", {{"name", "prior σ"}, {"unit", "m/s"}}}, {"cells", cells}, {"series", tree}});
}

// The candidate the trained rule flew on each test truth (one series per truth regime when the
// instance has routing.truth_regimes) against the best candidate in hindsight.
void choices_chart_and_figure(const RoutingGroup& G, const Instance* inst, const json& ev, size_t candidates, ReportContext& ctx,
                              ReportSection& sec) {
  const auto chosen = ev["chosen"].get<std::vector<int>>();
  const auto oracle = ev["oracle_chosen"].get<std::vector<int>>();
  const auto regime = ev["regime"].get<std::vector<int>>();
  std::ostringstream cd;
  for (size_t t = 0; t < chosen.size(); ++t) cd << t << " " << chosen[t] << " " << oracle[t] << " " << regime[t] << "\n";
  json opts = json::array();
  for (size_t t = 0; t < oracle.size(); ++t) opts.push_back({static_cast<double>(t), static_cast<double>(oracle[t])});
  json series = json::array();
  series.push_back({{"name", "oracle (best in hindsight)"}, {"color", "#7a0403"}, {"type", "points"}, {"symbol", "emptyCircle"},
                    {"size", 12}, {"points", opts}});
  const std::string cf = ctx.plotter.data(G.base + "-choices.dat", cd.str());
  std::ostringstream b;
  b << "set xlabel 'test truth'\nset ylabel 'candidate'\nset ytics 1\nset yrange [-0.5:" << candidates - 0.5 << "]\nset grid\n";
  b << "set xrange [-0.5:" << chosen.size() - 0.5 << "]\n";
  b << "set title \"" << G.qname << ": per-truth choice of " << gnuplot_plain_quote(G.trained->solver)
    << " and the best candidate in hindsight\" noenhanced\n";
  b << "set key outside right top noenhanced\n";
  b << "plot '" << cf << "' u 1:3 w points pt 6 ps 1.6 lc rgb '#7a0403' title 'oracle'";
  const std::vector<double> shifts = inst && inst->routing ? inst->routing->regime_shift_m : std::vector<double>{};
  const char* colours[] = {"#4686fb", "#e4460a", "#1be5b5", "#7a0403", "#fbb938"};
  auto policy_points = [&](int g) {  // g < 0: every truth
    json p = json::array();
    for (size_t t = 0; t < chosen.size(); ++t)
      if (g < 0 || (t < regime.size() && regime[t] == g)) p.push_back({static_cast<double>(t), static_cast<double>(chosen[t])});
    return p;
  };
  if (shifts.empty()) {
    b << ", '' u 1:2 w points pt 7 ps 0.8 lc rgb '#4686fb' title 'policy'";
    series.push_back({{"name", G.trained->solver}, {"color", "#4686fb"}, {"type", "points"}, {"size", 7}, {"points", policy_points(-1)}});
  } else {
    for (size_t g = 0; g < shifts.size(); ++g) {
      b << ", '' u 1:($4 == " << g << " ? $2 : 1/0) w points pt 7 ps 0.8 lc rgb '" << colours[g % 5]
        << "' title 'policy, thermocline shift " << num(shifts[g], "%+g") << " m'";
      series.push_back({{"name", G.trained->solver + ", thermocline shift " + num(shifts[g], "%+g") + " m"},
                        {"color", colours[g % 5]}, {"type", "points"}, {"size", 7}, {"points", policy_points(static_cast<int>(g))}});
    }
  }
  b << "\n";
  ctx.plotter.render(G.base + "-choices", 1100, 380, b.str());
  const std::string cap = "Candidate flown by the policy on each test truth (dots, one colour per truth regime when the instance "
                          "has routing.truth_regimes) and the best candidate in hindsight (circles).";
  sec.figures.push_back({G.base + "-choices", "Per-truth choices", cap});
  sec.charts.push_back({{"kind", "plane"}, {"title", G.inst_name + ": per-truth choice of " + G.trained->solver + " and the best candidate in hindsight"},
                        {"caption", cap}, {"height", 360},
                        {"x", {{"name", "test truth"}, {"min", -0.5}, {"max", static_cast<double>(chosen.size()) - 0.5}}},
                        {"y", {{"name", "candidate"}, {"min", -0.5}, {"max", static_cast<double>(candidates) - 0.5}}},
                        {"series", series}});
}

// The tree and the per-truth choices, from the trained run's stored policy (if any).
void policy_charts_and_figures(const RoutingGroup& G, ReportContext& ctx, ReportSection& sec) {
  const json pol = G.trained ? policy_of(*G.trained) : json(nullptr);
  if (pol.is_null() || !pol.contains("candidates")) return;
  const Instance* inst = G.trained->parsed.get();  // parsed once by load_runs()
  const auto cands = pol["candidates"].get<std::vector<std::vector<double>>>();
  const json ev = pol.contains("meta") && pol["meta"].contains("evaluation") ? pol["meta"]["evaluation"] : json(nullptr);
  std::vector<int> use(cands.size(), 0);
  size_t flights = 1;
  if (!ev.is_null()) {
    const auto chosen = ev["chosen"].get<std::vector<int>>();
    for (int c : chosen) ++use[static_cast<size_t>(c)];
    flights = chosen.size();
  }
  if (inst) tree_chart_and_figure(G, *inst, cands, pol.value("stage_spacing_m", 1000.0), use, flights, ctx, sec);
  if (!ev.is_null()) choices_chart_and_figure(G, inst, ev, cands.size(), ctx, sec);
}

}  // namespace

std::vector<ReportSection> routing_sections(ReportContext& ctx) {
  std::map<std::string, std::vector<const StoredRun*>> by_instance;
  for (const auto& r : ctx.runs)
    if (r.problem.rfind("adaptive_routing", 0) == 0 && r.has_value) by_instance[r.instance_hash + "|" + r.problem].push_back(&r);
  std::vector<ReportSection> out;
  for (const auto& [key, M] : by_instance) {
    RoutingGroup G(key, M);
    ReportSection sec;
    sec.title = G.inst_name + " / adaptive routing";
    sec.id = G.base;
    sec.html = rules_table(G);
    bars_chart_and_figure(G, ctx, sec);
    policy_charts_and_figures(G, ctx, sec);
    if (!sec.figures.empty()) out.push_back(std::move(sec));
  }
  const std::vector<AdaptivityPoint> pts = adaptivity_points(ctx.runs);
  if (!pts.empty()) out.push_back(adaptivity_section(pts, ctx));
  return out;
}

}  // namespace areabench::runner
