// Parameter (IntegerReal) problems in `evaluate` and `solve`: --params p=20,gamma=0.5, the JSON
// "params" object and, for yoyo_params, --tracks FILE (the flown track of each truth).
#include <cmath>
#include <sstream>
#include <fmt/format.h>
#include <iostream>
#include <optional>

#include "areabench/errors.hpp"
#include "areabench/fileio.hpp"
#include "areabench/params.hpp"
#include "areabench/problems/yoyo_params.hpp"
#include "areabench/sim/track.hpp"
#include "areabench/status_line.hpp"
#include "cmd_yoyo.hpp"

namespace areabench::cli {

std::vector<double> parse_param_values(const ParamProblem& p, const std::string& text, const std::string& option) {
  const auto& vars = p.variables();
  std::vector<double> x(vars.size(), std::nan(""));
  std::vector<bool> given(vars.size(), false);
  std::string known;
  for (const auto& v : vars) known += (known.empty() ? "" : ", ") + v.name;
  // NAME=VALUE items separated by single commas: no empty item (",,", a leading or trailing
  // comma), every name once.
  std::vector<std::string> items;
  for (size_t pos = 0;;) {
    const size_t comma = text.find(',', pos);
    items.push_back(text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  for (const std::string& item : items) {
    if (item.empty())
      throw Exit{kExitBadInput, option + " '" + text + "': expected NAME=VALUE pairs (" + known +
                                    ") separated by single commas, got an empty item (a leading, doubled or trailing comma)"};
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw Exit{kExitBadInput, option + ": expected NAME=VALUE pairs (" + known + "), got '" + item + "'"};
    const std::string key = item.substr(0, eq), val = item.substr(eq + 1);
    size_t i = 0;
    while (i < vars.size() && vars[i].name != key) ++i;
    if (i == vars.size()) throw Exit{kExitBadInput, option + ": unknown parameter '" + key + "'; expected " + known};
    if (given[i]) throw Exit{kExitBadInput, option + " '" + text + "': parameter '" + key + "' given twice; expected each of " + known + " once"};
    // Decimal or scientific notation (params.hpp's strict parser); "inf" for gamma = +inf.
    const std::optional<double> parsed = val == "inf" ? std::optional<double>(HUGE_VAL) : parse_number(val);
    if (!parsed) throw Exit{kExitBadInput, option + ": " + key + ": expected a number (or inf), got '" + val + "'"};
    const double v = *parsed;
    x[i] = v;
    given[i] = true;
  }
  for (size_t i = 0; i < vars.size(); ++i)
    if (!given[i]) throw Exit{kExitBadInput, option + ": missing " + vars[i].name + " (expected " + known + ")"};
  Solution s;
  s.params = x;
  try {
    p.check(s);
  } catch (const InfeasibleSolution& e) {
    throw Exit{kExitBadInput, option + ": " + e.what()};
  }
  return x;
}

namespace {

// The tracks of the reported figure's truths (the test stream under seeding=streams).
json tracks_json(const YoyoParamsProblem& yp, const std::vector<double>& x) {
  const auto& obj = yp.report_objective();
  const int p = static_cast<int>(std::lround(x[0]));
  const auto score = obj.score(p, x[1]);
  const auto tracks = obj.tracks(p, x[1]);
  json out = json::array();
  for (size_t t = 0; t < tracks.size(); ++t) {
    const auto& tr = tracks[t];
    json v = json::array();
    json kinds = json::array();
    for (const auto& q : tr.vertices) v.push_back({q.x(), q.y()});
    for (auto k : tr.kinds) kinds.push_back(sim::to_string(k));
    std::vector<double> r, z, c, ts;
    for (const auto& s : tr.samples) r.push_back(s.r_m), z.push_back(s.z_m), c.push_back(s.c_m_s), ts.push_back(s.t_s);
    out.push_back({{"truth", t},
                   {"posterior", score.per_truth[t].posterior},
                   {"unit", obj.unit()},
                   {"vertices_m", v},
                   {"vertex_kinds", kinds},
                   {"turns", tr.turns()},
                   {"samples", {{"r_m", r}, {"z_m", z}, {"c_m_s", c}, {"t_s", ts}}}});
  }
  return out;
}

}  // namespace

void evaluate_param_problem(const Instance& inst, const std::string& file, Problem& problem,
                            const std::string& params_text, const std::string& tracks_file, bool as_json) {
  auto* pp = dynamic_cast<ParamProblem*>(&problem);
  if (!pp) throw Exit{kExitBadInput, "--params: problem '" + problem.name() + "' is decided by a path (use --path)"};
  if (params_text.empty()) throw Exit{kExitBadInput, "--params: required for problem " + problem.name()};
  const std::vector<double> x = parse_param_values(*pp, params_text, "--params");
  if (!tracks_file.empty()) check_output_path(tracks_file, "--tracks");  // before the tracks are flown
  Solution s;
  s.params = x;
  StatusLine status("evaluate " + problem.name() + " on " + inst.name);  // stderr, on a terminal only
  status.update("scoring " + params_object(*pp, x).dump() + " over the simulated truths");
  const auto values = problem.report(s);
  status.close();
  auto* yp = dynamic_cast<YoyoParamsProblem*>(pp);
  if (!tracks_file.empty()) {
    if (!yp) throw Exit{kExitBadInput, "--tracks: only the yoyo_params problem flies tracks"};
    json t = {{"instance", inst.name}, {"params", params_object(*pp, x)}, {"tracks", tracks_json(*yp, x)}};
    write_file_atomic(tracks_file, t.dump(), "--tracks");
  }
  if (as_json) {
    json j = {{"instance", inst.name}, {"file", file}, {"problem", problem.name()}, {"params", params_object(*pp, x)},
              {"objectives", objectives_json(values)}};
    if (yp) {
      const auto& o = yp->report_objective();
      const YoyoStreams& st = yp->streams();
      j["evaluator"] = yoyo::to_string(o.options().evaluator);
      j["truths"] = o.options().truths;
      j["seed"] = st.key;
      j["seeding"] = to_string(st.seeding);
      j["figures_stream"] = st.seeding == Seeding::Streams ? "test" : "legacy";
      j["streams"] = runner::yoyo_streams_json(*yp);
      if (o.options().evaluator == yoyo::Evaluator::MonteCarlo) j["realizations"] = o.options().realizations;
    }
    if (!tracks_file.empty()) j["tracks_file"] = tracks_file;
    print_json(j);
    return;
  }
  std::cout << "params     " << params_object(*pp, x).dump() << "\n";
  for (const auto& v : values) std::cout << v.name << " = " << format_value(v.value) << " " << v.unit << "\n";
  std::cout << totals_note(values);
}

}  // namespace areabench::cli
