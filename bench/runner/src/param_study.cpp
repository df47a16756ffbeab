#include "areabench/runner/param_study.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "areabench/problems/yoyo_params.hpp"
#include "areabench/sim/track.hpp"

namespace areabench::runner {

namespace {

using json = nlohmann::json;

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double read_figure(const json& v) { return v.is_number() ? v.get<double>() : std::nan(""); }
double read_x(const json& v) { return v.is_number() ? v.get<double>() : HUGE_VAL; }

FlownTrack flown(const std::string& label, const sim::Track& t, int p, double gamma) {
  FlownTrack f;
  f.label = label;
  f.params = {static_cast<double>(p), gamma};
  for (const auto& v : t.vertices) f.vertices_m.push_back({v.x(), v.y()});
  const size_t n = t.samples.size(), step = std::max<size_t>(1, (n + kMaxTrackSamples - 1) / kMaxTrackSamples);
  for (size_t i = 0; i < n; i += step) f.samples.push_back({t.samples[i].r_m, t.samples[i].z_m, t.samples[i].c_m_s});
  return f;
}

// "f(p=20,gamma=0.5)" -> (20, 0.5): the legacy result keys of ParamEvaluator::write_stats.
bool parse_legacy_key(const std::string& k, const std::string& prefix, double& p, double& g) {
  if (k.rfind(prefix + "(p=", 0) != 0 || k.back() != ')') return false;
  const auto comma = k.find(",gamma=");
  if (comma == std::string::npos) return false;
  const size_t p0 = prefix.size() + 3;
  p = std::strtod(k.substr(p0, comma - p0).c_str(), nullptr);
  g = std::strtod(k.substr(comma + 7, k.size() - 1 - comma - 7).c_str(), nullptr);
  return std::isfinite(p) && !std::isnan(g);
}

}  // namespace

std::string study_to_json(const ParamStudy& s) {
  if (s.empty()) return "";
  json pts = json::array(), tracks = json::array();
  for (const auto& p : s.points) {
    json x = json::array();
    for (double v : p.x) x.push_back(finite_or_null(v));
    pts.push_back({{"x", x}, {"f", finite_or_null(p.f)}, {"se", finite_or_null(p.se)}, {"dse", finite_or_null(p.dse)}});
  }
  for (const auto& t : s.tracks) {
    json params = json::array(), samples = json::array();
    for (double v : t.params) params.push_back(finite_or_null(v));
    for (const auto& q : t.samples) samples.push_back({q[0], q[1], finite_or_null(q[2])});
    tracks.push_back({{"label", t.label}, {"params", params}, {"truth", t.truth}, {"vertices_m", t.vertices_m}, {"samples", samples}});
  }
  return json{{"variables", s.variables}, {"points", pts}, {"tracks", tracks}}.dump();
}

ParamStudy study_from_json(const std::string& text) {
  ParamStudy s;
  if (text.empty()) return s;
  try {
    const json j = json::parse(text);
    s.variables = j.at("variables").get<std::vector<std::string>>();
    for (const auto& p : j.at("points")) {
      ScoredPoint q;
      for (const auto& v : p.at("x")) q.x.push_back(read_x(v));
      q.f = read_figure(p.at("f"));
      q.se = read_figure(p.at("se"));
      q.dse = read_figure(p.at("dse"));
      s.points.push_back(std::move(q));
    }
    for (const auto& t : j.at("tracks")) {
      FlownTrack f;
      f.label = t.at("label").get<std::string>();
      for (const auto& v : t.at("params")) f.params.push_back(read_x(v));
      f.truth = t.at("truth").get<int>();
      f.vertices_m = t.at("vertices_m").get<std::vector<std::array<double, 2>>>();
      for (const auto& q : t.at("samples")) f.samples.push_back({q.at(0).get<double>(), q.at(1).get<double>(), read_figure(q.at(2))});
      s.tracks.push_back(std::move(f));
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("malformed study_json: ") + e.what());
  }
  return s;
}

ParamStudy study_from_legacy_stats(const std::map<std::string, double>& stats) {
  std::map<std::pair<double, double>, ScoredPoint> by_x;
  for (const char* prefix : {"f", "se", "dse"})
    for (const auto& [k, v] : stats) {
      double p, g;
      if (!parse_legacy_key(k, prefix, p, g)) continue;
      if (prefix[0] != 'f' && !by_x.count({p, g})) continue;  // a figure without its f
      ScoredPoint& q = by_x[{p, g}];
      q.x = {p, g};
      (prefix[0] == 'f' ? q.f : prefix[0] == 's' ? q.se : q.dse) = v;
    }
  ParamStudy s;
  for (auto& [x, q] : by_x)
    if (std::isfinite(q.f)) s.points.push_back(std::move(q));
  if (!s.points.empty()) s.variables = {"p", "gamma"};
  return s;
}

ParamStudy param_study(Problem& problem, const Solution& solution) {
  ParamStudy s;
  const auto* yp = dynamic_cast<const YoyoParamsProblem*>(&problem);
  if (!yp) return s;
  s.variables = {"p", "gamma"};
  const yoyo::YoyoObjective& obj = yp->yoyo_objective();
  const std::vector<double> x0 = yp->default_point();
  const auto scored = obj.scored();
  const yoyo::YoyoScore* s0 = nullptr;  // the default point, when scored: the pairing of dse
  for (const auto& [k, v] : scored)
    if (k.first == static_cast<int>(std::lround(x0[0])) && k.second == x0[1] && v.per_truth.size() >= 2) s0 = &v;
  for (const auto& [k, v] : scored) {
    ScoredPoint q;
    q.x = {static_cast<double>(k.first), k.second};
    q.f = v.value;
    q.se = v.std_error;
    if (s0 && v.per_truth.size() == s0->per_truth.size()) {  // as ParamEvaluator::write_stats
      const double n = static_cast<double>(v.per_truth.size());
      double mean = 0, ss = 0;
      for (size_t t = 0; t < v.per_truth.size(); ++t) mean += (v.per_truth[t].posterior - s0->per_truth[t].posterior) / n;
      for (size_t t = 0; t < v.per_truth.size(); ++t) ss += std::pow(v.per_truth[t].posterior - s0->per_truth[t].posterior - mean, 2);
      q.dse = std::sqrt(ss / (n - 1) / n);
    }
    s.points.push_back(std::move(q));
  }
  const yoyo::YoyoObjective& fly = yp->report_objective();
  const int p0 = static_cast<int>(std::lround(x0[0]));
  if (solution.params.size() == 2) {
    const int p = static_cast<int>(std::lround(solution.params[0]));
    s.tracks.push_back(flown("solution", fly.tracks(p, solution.params[1], 1).front(), p, solution.params[1]));
  }
  s.tracks.push_back(flown("default", fly.tracks(p0, x0[1], 1).front(), p0, x0[1]));
  s.tracks.push_back(flown("gamma=inf", fly.tracks(p0, HUGE_VAL, 1).front(), p0, HUGE_VAL));
  return s;
}

const ScoredPoint* find_point(const ParamStudy& s, const std::vector<double>& x) {
  for (const auto& q : s.points) {
    if (q.x.size() != x.size()) continue;
    bool same = true;
    for (size_t i = 0; i < x.size() && same; ++i)
      same = q.x[i] == x[i] || std::abs(q.x[i] - x[i]) <= 1e-9 * std::max(1.0, std::abs(x[i]));
    if (same) return &q;
  }
  return nullptr;
}

}  // namespace areabench::runner
