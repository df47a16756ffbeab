#include "areabench/routing/policy.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "areabench/errors.hpp"
#include "areabench/fileio.hpp"
#include "areabench/format.hpp"
#include "json_reader.hpp"

namespace areabench::routing {

using json = nlohmann::json;

const char* to_string(Rule r) {
  switch (r) {
    case Rule::KernelQ: return "kernel_q";
    case Rule::Knn: return "knn";
    case Rule::Static: return "static";
    case Rule::Oracle: return "oracle";
    case Rule::Replan: return "replan";
    case Rule::Rollout: return "rollout";
  }
  return "?";
}

const char* to_string(FeatureSpace s) {
  switch (s) {
    case FeatureSpace::Raw: return "raw";
    case FeatureSpace::Posterior: return "posterior";
    case FeatureSpace::Both: return "both";
  }
  return "?";
}

FeatureSpace parse_feature_space(const std::string& s) {
  if (s == "raw") return FeatureSpace::Raw;
  if (s == "posterior") return FeatureSpace::Posterior;
  if (s == "both") return FeatureSpace::Both;
  throw std::invalid_argument("unknown feature space '" + s + "'; known: raw, posterior, both");
}

Rule parse_rule(const std::string& s) {
  if (s == "kernel_q") return Rule::KernelQ;
  if (s == "knn") return Rule::Knn;
  if (s == "static") return Rule::Static;
  if (s == "oracle") return Rule::Oracle;
  if (s == "replan") return Rule::Replan;
  if (s == "rollout") return Rule::Rollout;
  throw std::invalid_argument("unknown routing rule '" + s + "'; known: kernel_q, knn, static, oracle, replan, rollout");
}

namespace {

bool same_depth(double a, double b) { return std::abs(a - b) <= 1e-6; }

bool same_prefix(const std::vector<double>& c, const std::vector<double>& prefix) {
  if (c.size() < prefix.size()) return false;
  for (size_t i = 0; i < prefix.size(); ++i)
    if (!same_depth(c[i], prefix[i])) return false;
  return true;
}

}  // namespace

std::vector<DecisionNode> tree_nodes(const std::vector<std::vector<double>>& cands, int window) {
  if (cands.empty()) throw std::invalid_argument("candidate tree: expected at least one candidate (the base path)");
  const size_t len = cands[0].size();
  if (len < 2) throw std::invalid_argument("candidate tree: expected paths z0..zN with N >= 1");
  for (size_t c = 0; c < cands.size(); ++c) {
    if (cands[c].size() != len)
      throw std::invalid_argument("candidate tree: candidate " + std::to_string(c) + " has " +
                                  std::to_string(cands[c].size()) + " waypoints, expected " + std::to_string(len));
    if (!same_depth(cands[c][0], cands[0][0]))
      throw std::invalid_argument("candidate tree: candidate " + std::to_string(c) + " does not start at z0 of the base path");
    for (size_t d = 0; d < c; ++d)
      if (same_prefix(cands[c], cands[d]))
        throw std::invalid_argument("candidate tree: candidates " + std::to_string(d) + " and " + std::to_string(c) + " are the same path");
  }
  const int N = static_cast<int>(len) - 1;
  std::vector<DecisionNode> nodes;
  // Groups of candidates sharing z0..zk, stage by stage; a group splits into children by z_{k+1}.
  std::vector<std::vector<int>> groups{{}};
  for (size_t c = 0; c < cands.size(); ++c) groups[0].push_back(static_cast<int>(c));
  for (int k = 0; k < N; ++k) {
    std::vector<std::vector<int>> next;
    for (const auto& g : groups) {
      std::vector<double> children;
      std::vector<std::vector<int>> members;
      for (int c : g) {
        const double z = cands[c][k + 1];
        size_t j = 0;
        while (j < children.size() && !same_depth(children[j], z)) ++j;
        if (j == children.size()) {
          children.push_back(z);
          members.emplace_back();
        }
        members[j].push_back(c);
      }
      if (children.size() > 1) {
        DecisionNode n;
        n.stage = k;
        n.prefix_m.assign(cands[g[0]].begin(), cands[g[0]].begin() + k + 1);
        n.children_m = children;
        n.child_candidates = members;
        // Reference: the child of the lowest-index candidate through this node (the base path's on it).
        int best = 0;
        for (size_t j = 0; j < members.size(); ++j)
          if (*std::min_element(members[j].begin(), members[j].end()) <
              *std::min_element(members[best].begin(), members[best].end()))
            best = static_cast<int>(j);
        n.reference = best;
        n.first_segment = window > 0 ? std::max(1, k - window + 1) : 1;
        nodes.push_back(std::move(n));
      }
      for (auto& m : members) next.push_back(std::move(m));
    }
    groups = std::move(next);
  }
  return nodes;
}

void segment_features(const CtdSample* s, int n, int groups, double* out) {
  if (n <= 0) {
    for (int j = 0; j < groups; ++j) out[j] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  if (n < groups) {  // too few samples: each group takes one sample, the last repeats
    for (int j = 0; j < groups; ++j) out[j] = s[std::min(j, n - 1)].c_m_s;
    return;
  }
  const int base = n / groups, extra = n % groups;
  int i = 0;
  for (int j = 0; j < groups; ++j) {
    const int len = base + (j < extra ? 1 : 0);
    double sum = 0;
    for (int e = i + len; i < e; ++i) sum += s[i].c_m_s;
    out[j] = sum / len;
  }
}

Choice decide(const Policy& p, const DecisionNode& n, const double* raw, double* scratch) {
  Choice ch;
  const int nc = n.child_count();
  ch.child = n.reference;
  if (p.rule == Rule::Static) return ch;
  if (p.rule == Rule::Oracle) throw std::logic_error("an oracle policy cannot decide from data (it needs the future)");
  if (p.rule == Rule::Replan || p.rule == Rule::Rollout)
    throw std::logic_error(std::string("a ") + to_string(p.rule) + " policy plans on the OA posterior with the PE: not on board");
  const int d0 = n.dims(), T = n.train_count, d = n.space_dims();
  double* x = scratch;           // d0: standardised raw features
  double* dist = scratch + d0;   // T
  for (int j = 0; j < d0; ++j) x[j] = (raw[j] - n.feature_mean[j]) / n.feature_sd[j];
  if (n.projected > 0) {
    // The distance space: [x (Both)] followed by the posterior-mean features P·x.
    double* v = scratch + d0 + T + 1;  // d
    const int o = n.raw_in_space ? d0 : 0;
    if (n.raw_in_space) std::copy(x, x + d0, v);
    for (int e = 0; e < n.projected; ++e) {
      const double* pr = n.projection.data() + static_cast<size_t>(e) * d0;
      double s = 0;
      for (int j = 0; j < d0; ++j) s += pr[j] * x[j];
      v[o + e] = s;
    }
    x = v;
  }
  double dmin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < T; ++i) {
    const double* xi = n.train_x.data() + static_cast<size_t>(i) * d;
    double s = 0;
    for (int j = 0; j < d; ++j) {
      const double e = x[j] - xi[j];
      s += e * e;
    }
    dist[i] = s;
    dmin = std::min(dmin, s);
  }
  const double penalty = p.h * n.q_scale;
  ch.score.assign(nc, 0.0);
  if (p.rule == Rule::KernelQ) {
    // Normalised weights; shifting by the nearest distance changes no ratio and avoids underflow.
    double wsum = 0;
    for (int i = 0; i < T; ++i) {
      const double w = std::exp(-(dist[i] - dmin) / n.L);
      wsum += w;
      const double* q = n.train_q.data() + static_cast<size_t>(i) * nc;
      for (int u = 0; u < nc; ++u) ch.score[u] += w * q[u];
    }
    for (int u = 0; u < nc; ++u) ch.score[u] = ch.score[u] / wsum + (u == n.reference ? 0.0 : penalty);
    for (int u = 0; u < nc; ++u)
      if (ch.score[u] < ch.score[ch.child]) ch.child = u;
    return ch;
  }
  // knn: k smallest distances (partial selection on indices), then votes.
  const int k = std::min(n.k, T);
  std::vector<int> idx(T);
  for (int i = 0; i < T; ++i) idx[i] = i;
  std::nth_element(idx.begin(), idx.begin() + (k - 1), idx.end(),
                   [&](int a, int b) { return dist[a] < dist[b] || (dist[a] == dist[b] && a < b); });
  for (int r = 0; r < k; ++r) {
    const double* q = n.train_q.data() + static_cast<size_t>(idx[r]) * nc;
    int best = n.reference;
    for (int u = 0; u < nc; ++u)
      if (u != n.reference && q[u] + penalty < q[best] + (best == n.reference ? 0.0 : penalty)) best = u;
    ch.score[best] += 1;
  }
  for (int u = 0; u < nc; ++u)
    if (ch.score[u] > ch.score[ch.child]) ch.child = u;
  return ch;
}

namespace {

int find_node(const Policy& p, int stage, const std::vector<double>& prefix) {
  for (size_t i = 0; i < p.nodes.size(); ++i) {
    const auto& n = p.nodes[i];
    if (n.stage != stage) continue;
    bool same = true;
    for (int j = 0; j <= stage && same; ++j) same = same_depth(n.prefix_m[j], prefix[j]);
    if (same) return static_cast<int>(i);
  }
  return -1;
}

// The unique z_{k+1} of the candidates through prefix z0..zk (no decision node there).
double only_continuation(const Policy& p, const std::vector<double>& prefix) {
  for (const auto& c : p.candidates)
    if (same_prefix(c, prefix)) return c[prefix.size()];
  throw std::logic_error("routing policy: no candidate continues the flown prefix (corrupt tree)");
}

}  // namespace

std::vector<double> walk(const Policy& p, const FeatureSource& src, int stages, int* candidate,
                         std::vector<std::pair<int, int>>* decisions) {
  std::vector<double> path{p.candidates.at(0)[0]};
  thread_local std::vector<double> feats, scratch;
  for (int k = 0; k < stages; ++k) {
    const int ni = find_node(p, k, path);
    if (ni < 0) {
      path.push_back(only_continuation(p, path));
      continue;
    }
    const DecisionNode& n = p.nodes[ni];
    feats.resize(n.dims());
    for (int s = n.first_segment, o = 0; s <= k; ++s, o += p.groups) {
      const double* f = src.segment(s, path[s - 1], path[s]);
      std::copy(f, f + p.groups, feats.begin() + o);
    }
    scratch.resize(n.scratch_size());
    const Choice ch = decide(p, n, feats.data(), scratch.data());
    if (decisions) decisions->emplace_back(ni, ch.child);
    path.push_back(n.children_m[ch.child]);
  }
  if (candidate) {
    *candidate = -1;
    if (stages == p.stages())
      for (size_t c = 0; c < p.candidates.size(); ++c)
        if (same_prefix(p.candidates[c], path)) *candidate = static_cast<int>(c);
  }
  return path;
}

namespace {

constexpr double kMaxGapSpacings = 10;
constexpr double kCtdMinSpeed = 1300, kCtdMaxSpeed = 1800;  // m/s, as svp.mean_m_s (instances/README.md)

int segment_of(double r, double dr, int N) {
  const int s = static_cast<int>(std::floor(r / dr + 1e-9)) + 1;
  return std::clamp(s, 1, N);
}

class SampleSource : public FeatureSource {
 public:
  SampleSource(const Policy& p, const std::vector<CtdSample>& samples, int upto) : g_(p.groups) {
    const int N = p.stages();
    begin_.assign(N + 2, 0);
    // Samples are in flight order, so each segment is one contiguous run.
    std::vector<int> count(N + 1, 0);
    for (const auto& s : samples) ++count[segment_of(s.r_m, p.stage_spacing_m, N)];
    for (int s = 1; s <= N; ++s) begin_[s + 1] = begin_[s] + count[s];
    feats_.assign(static_cast<size_t>(N + 1) * g_, 0.0);
    for (int s = 1; s <= upto; ++s)
      segment_features(samples.data() + begin_[s], count[s], g_, feats_.data() + static_cast<size_t>(s) * g_);
  }
  const double* segment(int s, double, double) const override { return feats_.data() + static_cast<size_t>(s) * g_; }

 private:
  int g_;
  std::vector<int> begin_;
  std::vector<double> feats_;
};

}  // namespace

RouteResult route(const Policy& p, const std::vector<CtdSample>& samples) {
  if (p.rule == Rule::Oracle)
    throw std::invalid_argument("an oracle policy cannot be flown: it picks the best candidate in hindsight");
  if (p.rule == Rule::Replan || p.rule == Rule::Rollout)
    throw std::invalid_argument(std::string("a ") + to_string(p.rule) +
                                " policy re-plans with the OA posterior and the PE: `route` (no PE, no OA) cannot fly it");
  const int N = p.stages();
  const double dr = p.stage_spacing_m;
  // A CTD log has no holes: consecutive samples (and the first from r = 0) at most this far apart.
  const double max_gap = std::min(kMaxGapSpacings * p.sample_spacing_m, dr / 2);
  RouteResult res;
  int k = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    const std::string at = "CTD sample " + std::to_string(i + 1);
    if (!std::isfinite(s.r_m) || !std::isfinite(s.z_m) || !std::isfinite(s.c_m_s))
      throw std::invalid_argument(at + ": expected finite r_m, z_m, c_m_s");
    if (!(s.c_m_s >= kCtdMinSpeed && s.c_m_s <= kCtdMaxSpeed))
      throw std::invalid_argument(at + ": c_m_s = " + num(s.c_m_s, 6) + ": expected a sound speed in [" + num(kCtdMinSpeed, 6) + ", " +
                                  num(kCtdMaxSpeed, 6) + "] m/s (sea water; a value in km/s or a spike is not a measurement)");
    if (!(s.z_m >= 0 && s.z_m <= 11000))
      throw std::invalid_argument(at + ": z_m = " + num(s.z_m, 6) + ": expected a depth in [0, 11000] m");
    if (s.r_m < -1e-9 || s.r_m > N * dr + 1e-6)
      throw std::invalid_argument(at + ": range " + num(s.r_m, 6) + " m is outside the section [0, " + num(N * dr, 6) + "] m");
    const double prev = i > 0 ? samples[i - 1].r_m : 0.0;
    if (i > 0 && !(s.r_m > prev))
      throw std::invalid_argument(at + ": r_m = " + num(s.r_m, 6) + " m after " + num(prev, 6) +
                                  " m: expected samples in flight order, range strictly increasing (a repeated row or a reversed log)");
    if (s.r_m - prev > max_gap)
      throw std::invalid_argument(at + ": r_m = " + num(s.r_m, 6) + " m, " + num(s.r_m - prev, 6) + " m after " +
                                  (i > 0 ? "the previous sample" : std::string("the start (r = 0)")) + ": expected a gap of at most " +
                                  num(max_gap, 6) + " m (min(" + num(kMaxGapSpacings, 3) +
                                  " sample spacings, half a stage)); samples are missing there and the policy's features would be wrong");
  }
  if (!samples.empty()) {
    const double r = samples.back().r_m;
    const int s = segment_of(r, dr, N);
    // Segment s is complete when its last sample lies within one sample spacing of its end.
    k = (r + p.sample_spacing_m * (1 + 1e-6) >= s * dr) ? s : s - 1;
  }
  // Complete segments have samples (no gaps above); only the last one may be incomplete.
  SampleSource src(p, samples, k);
  std::vector<std::pair<int, int>> dec;
  res.path_m = walk(p, src, k, nullptr, &dec);
  res.stage = k;
  double next = 0;
  if (k >= N) {
    res.finished = true;
  } else {
    // The decision at waypoint k itself.
    const int ni = find_node(p, k, res.path_m);
    if (ni < 0) {
      next = only_continuation(p, res.path_m);
    } else {
      const DecisionNode& n = p.nodes[ni];
      std::vector<double> feats(n.dims()), scratch(n.scratch_size());
      for (int s = n.first_segment, o = 0; s <= k; ++s, o += p.groups) {
        const double* f = src.segment(s, 0, 0);
        std::copy(f, f + p.groups, feats.begin() + o);
      }
      for (double v : feats)
        if (!std::isfinite(v)) throw std::invalid_argument("CTD data: a completed segment has no samples");
      res.choice = decide(p, n, feats.data(), scratch.data());
      for (double v : res.choice.score)
        if (!std::isfinite(v)) throw NumericalError("routing decision at node " + std::to_string(ni) + ": a score is not finite");
      res.node = ni;
      next = n.children_m[res.choice.child];
    }
  }
  // Every sample on the path as the policy flies it: the flown legs, and for samples past
  // waypoint k the leg k -> k+1 just decided (the vehicle flew it after deciding there).
  for (size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    const int seg = segment_of(s.r_m, dr, N);
    const double z0 = res.path_m[seg - 1], z1 = seg <= k ? res.path_m[seg] : next;
    const double zp = z0 + (s.r_m - (seg - 1) * dr) / dr * (z1 - z0);
    if (std::abs(s.z_m - zp) > p.depth_tolerance_m)
      throw std::invalid_argument("CTD sample " + std::to_string(i + 1) + " at r = " + num(s.r_m, 6) + " m: depth " +
                                  num(s.z_m, 6) + " m is " + num(std::abs(s.z_m - zp), 6) + " m off the policy's path (" +
                                  num(zp, 6) + " m there, leg " + std::to_string(seg - 1) + " -> " + std::to_string(seg) +
                                  "; tolerance " + num(p.depth_tolerance_m, 6) + " m); the data do not follow this policy");
  }
  if (res.finished) return res;
  res.path_m.push_back(next);
  res.next_range_m = (k + 1) * dr;
  res.next_depth_m = next;
  return res;
}

// ---- policy file ----

namespace {

[[noreturn]] void bad(const std::string& file, const std::string& field, const std::string& what) {
  throw InputError(file, field, what);
}

const json& member(const json& o, const char* key, const std::string& file, const std::string& path) {
  if (!o.is_object() || !o.contains(key)) bad(file, path.empty() ? key : path + "." + key, "expected this field");
  const json& v = o.at(key);
  if (v.is_null()) bad(file, path.empty() ? key : path + "." + key, "expected a value, got null");
  return v;
}

std::string dotted(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }

// A closed range [lo, hi] (lo_open: (lo, hi]) with its unit, for the messages.
struct Range {
  double lo, hi;
  bool lo_open;
  const char* unit;
  bool holds(double v) const { return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi; }
  std::string text() const {
    return std::string(lo_open ? "(" : "[") + num(lo, 6) + ", " + num(hi, 6) + "]" + (*unit ? std::string(" ") + unit : "");
  }
};

double number(const json& o, const char* key, const std::string& file, const std::string& path, const Range& r) {
  const json& v = member(o, key, file, path);
  if (!v.is_number() || !std::isfinite(v.get<double>())) bad(file, dotted(path, key), "expected a finite number in " + r.text());
  const double x = v.get<double>();
  if (!r.holds(x)) bad(file, dotted(path, key), "expected a number in " + r.text() + ", got " + num(x, 6));
  return x;
}

long long integer(const json& o, const char* key, const std::string& file, const std::string& path, long long lo, long long hi) {
  const json& v = member(o, key, file, path);
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_integer()) bad(file, dotted(path, key), "expected an integer in " + range);
  // Unsigned values above 2^63 would wrap in get<long long>().
  if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi))
    bad(file, dotted(path, key), "expected an integer in " + range + ", got " + v.dump());
  const long long x = v.get<long long>();
  if (x < lo || x > hi) bad(file, dotted(path, key), "expected an integer in " + range + ", got " + std::to_string(x));
  return x;
}

std::vector<double> numbers(const json& v, const std::string& file, const std::string& path, const Range& r) {
  if (!v.is_array()) bad(file, path, "expected an array of numbers in " + r.text());
  std::vector<double> out;
  out.reserve(v.size());
  // The element's path is spelled only for an error: building it per element was a tenth of
  // the on-board load of a trained policy.
  const auto& a = v.get_ref<const json::array_t&>();
  for (size_t i = 0; i < a.size(); ++i) {
    const auto at = [&] { return path + "[" + std::to_string(i) + "]"; };
    const double* d = a[i].get_ptr<const double*>();  // a double (the common case) without the type switch
    if (!d && !a[i].is_number()) bad(file, at(), "expected a finite number in " + r.text());
    const double x = d ? *d : a[i].get<double>();
    if (!std::isfinite(x)) bad(file, at(), "expected a finite number in " + r.text());
    if (!r.holds(x)) bad(file, at(), "expected a number in " + r.text() + ", got " + num(x, 6));
    out.push_back(x);
  }
  return out;
}

// Physical and numerical ranges of the policy fields (problems/routing/README.md). They keep
// every decision finite: standardised features |x| <= 1.5e3 / 1e-9, squared distances, kernel
// sums and h * q_scale far below the double range.
constexpr Range kDepth{0, 11000, false, "m"};
constexpr Range kStageSpacing{0, 1e6, true, "m"};
constexpr Range kTolerance{0, 11000, false, "m"};
constexpr Range kH{0, 1e6, false, ""};
constexpr Range kL{0, 1e12, true, "(standardised units)^2"};
constexpr Range kQ{0, 1e100, false, "(terminal-cost unit)"};
constexpr Range kFeatureMean{1000, 2500, false, "m/s"};
constexpr Range kFeatureSd{1e-9, 1e4, false, "m/s"};
constexpr Range kTrainX{-1e6, 1e6, false, "(standardised)"};
constexpr Range kProjection{-1e6, 1e6, false, "(standardised units per standardised feature)"};
constexpr Range kAny{-1e300, 1e300, false, ""};

// Training rows are written with 7 significant digits (far below the noise of a feature or a Q
// sample): the file is a third of the size and loads within the on-board budget. Everything that
// decides reads the policy through the file text, so trainer, evaluation and vehicle agree.
double round7(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  return std::strtod(buf, nullptr);
}

json rows(const std::vector<double>& flat, int cols) {
  json a = json::array();
  if (cols == 0) return a;
  for (size_t i = 0; i < flat.size(); i += cols) {
    json r = json::array();
    for (size_t j = i; j < i + cols; ++j) r.push_back(round7(flat[j]));
    a.push_back(std::move(r));
  }
  return a;
}

std::vector<double> flat_rows(const json& v, int nrows, int cols, const std::string& file, const std::string& path,
                              const Range& range) {
  if (!v.is_array() || static_cast<int>(v.size()) != nrows)
    bad(file, path, "expected " + std::to_string(nrows) + " rows");
  std::vector<double> out;
  out.reserve(static_cast<size_t>(nrows) * cols);
  std::string row;
  for (int i = 0; i < nrows; ++i) {
    row.assign(path).append("[").append(std::to_string(i)).append("]");
    const auto r = numbers(v[i], file, row, range);
    if (static_cast<int>(r.size()) != cols) bad(file, row, "expected " + std::to_string(cols) + " values");
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

}  // namespace

std::string policy_to_json(const Policy& p) {
  json j;
  j["format"] = kPolicyFormat;
  j["version"] = p.space == FeatureSpace::Raw ? kPolicyVersion : kPolicyVersionProjected;
  j["rule"] = to_string(p.rule);
  j["stage_spacing_m"] = p.stage_spacing_m;
  j["sample_spacing_m"] = p.sample_spacing_m;
  j["depth_tolerance_m"] = p.depth_tolerance_m;
  j["features"] = {{"kind", "segment_group_mean_sound_speed"},
                   {"unit", "m/s"},
                   {"groups", p.groups},
                   {"window", p.window},
                   {"standardised", "(x - feature_mean) / feature_sd, training statistics per node"}};
  if (p.space != FeatureSpace::Raw) {
    j["features"]["space"] = to_string(p.space);
    j["features"]["projection"] =
        "nodes[].projection rows map the standardised raw features to standardised posterior-mean features (best linear "
        "predictor on the training truths of the mean sound speed of each child's next segment and of its later segments)";
  }
  j["h"] = p.h;
  j["candidates"] = p.candidates;
  json nodes = json::array();
  for (const auto& n : p.nodes) {
    json o;
    o["stage"] = n.stage;
    o["prefix_m"] = n.prefix_m;
    o["children_m"] = n.children_m;
    o["reference"] = n.reference;
    o["child_candidates"] = n.child_candidates;
    o["first_segment"] = n.first_segment;
    o["L"] = n.L;
    o["k"] = n.k;
    o["q_scale"] = n.q_scale;
    o["feature_mean"] = n.feature_mean;
    o["feature_sd"] = n.feature_sd;
    if (n.projected > 0) o["projection"] = rows(n.projection, n.dims());
    o["train_x"] = rows(n.train_x, n.space_dims());
    o["train_q"] = rows(n.train_q, n.child_count());
    nodes.push_back(std::move(o));
  }
  j["nodes"] = std::move(nodes);
  json meta = json::parse(p.meta_json, nullptr, false);
  j["meta"] = meta.is_discarded() ? json::object() : meta;
  return j.dump() + "\n";  // compact: whitespace would double the load time
}

Policy parse_policy(const std::string& text, const std::string& file) {
  // The fast reader takes well-formed files; nlohmann judges everything it does not take.
  json j;
  if (!detail::fast_json_parse(text, j)) j = json::parse(text, nullptr, false);
  if (j.is_discarded()) bad(file, "(document)", "expected a JSON policy file");
  if (!j.is_object()) bad(file, "(document)", "expected a JSON object");
  if (!j.contains("format") || j["format"] != kPolicyFormat) bad(file, "format", std::string("expected \"") + kPolicyFormat + "\"");
  const json& vj = member(j, "version", file, "");
  if (!vj.is_number_integer() || (vj.get<double>() != kPolicyVersion && vj.get<double>() != kPolicyVersionProjected))
    bad(file, "version",
        "expected " + std::to_string(kPolicyVersion) + " or " + std::to_string(kPolicyVersionProjected) +
            " (this build reads versions 1 and 2), got " + vj.dump());
  const int version = vj.get<int>();
  Policy p;
  const json& rule = member(j, "rule", file, "");
  if (!rule.is_string()) bad(file, "rule", "expected a string");
  try {
    p.rule = parse_rule(rule.get<std::string>());
  } catch (const std::invalid_argument& e) {
    bad(file, "rule", e.what());
  }
  p.stage_spacing_m = number(j, "stage_spacing_m", file, "", kStageSpacing);
  p.sample_spacing_m = number(j, "sample_spacing_m", file, "", Range{0, p.stage_spacing_m, true, "m (at most stage_spacing_m)"});
  p.depth_tolerance_m = number(j, "depth_tolerance_m", file, "", kTolerance);
  const json& f = member(j, "features", file, "");
  p.groups = static_cast<int>(integer(f, "groups", file, "features", 1, 10000));
  p.window = static_cast<int>(integer(f, "window", file, "features", 0, 10000));
  // Version 2 names its distance space (posterior / both); version 1 is the raw features.
  if (version == kPolicyVersionProjected) {
    const json& sj = member(f, "space", file, "features");
    try {
      p.space = sj.is_string() ? parse_feature_space(sj.get<std::string>()) : FeatureSpace::Raw;
    } catch (const std::invalid_argument& e) {
      bad(file, "features.space", e.what());
    }
    if (!sj.is_string() || p.space == FeatureSpace::Raw)
      bad(file, "features.space", "expected \"posterior\" or \"both\" in a version 2 file (raw features are version 1)");
  } else if (f.contains("space")) {
    bad(file, "features.space", "expected no space in a version 1 file (raw features); posterior / both are version 2");
  }
  p.h = number(j, "h", file, "", kH);
  const json& cj = member(j, "candidates", file, "");
  if (!cj.is_array() || cj.empty()) bad(file, "candidates", "expected a non-empty array of paths");
  for (size_t c = 0; c < cj.size(); ++c) {
    const std::string at = "candidates[" + std::to_string(c) + "]";
    p.candidates.push_back(numbers(cj[c], file, at, kDepth));
    if (p.candidates.back().size() > 10001) bad(file, at, "expected at most 10001 waypoints (10000 stages)");
  }
  std::vector<DecisionNode> expect;
  try {
    expect = tree_nodes(p.candidates, p.window);
  } catch (const std::invalid_argument& e) {
    bad(file, "candidates", e.what());
  }
  const json& nj = member(j, "nodes", file, "");
  if (!nj.is_array() || nj.size() != expect.size())
    bad(file, "nodes", "expected " + std::to_string(expect.size()) + " decision nodes (one per branching prefix of the candidates)");
  const bool trained = p.rule == Rule::KernelQ || p.rule == Rule::Knn;
  for (size_t i = 0; i < nj.size(); ++i) {
    const std::string path = "nodes[" + std::to_string(i) + "]";
    const json& o = nj[i];
    DecisionNode n = expect[i];
    // The tree fields are derived from the candidates; a file must state them as the tree has them.
    const long long stage = integer(o, "stage", file, path, 0, p.stages() - 1);
    if (stage != n.stage) bad(file, path + ".stage", "expected " + std::to_string(n.stage) + " (tree order), got " + std::to_string(stage));
    const auto pre = numbers(member(o, "prefix_m", file, path), file, path + ".prefix_m", kDepth);
    bool same = pre.size() == n.prefix_m.size();
    for (size_t u = 0; same && u < pre.size(); ++u) same = same_depth(pre[u], n.prefix_m[u]);
    if (!same) bad(file, path + ".prefix_m", "expected the prefix z0..z" + std::to_string(n.stage) + " of the candidate tree (" + std::to_string(n.prefix_m.size()) + " depths)");
    const auto ch = numbers(member(o, "children_m", file, path), file, path + ".children_m", kDepth);
    if (ch.size() != n.children_m.size()) bad(file, path + ".children_m", "expected the children of the candidate tree");
    for (size_t u = 0; u < ch.size(); ++u)
      if (!same_depth(ch[u], n.children_m[u])) bad(file, path + ".children_m", "expected the children of the candidate tree");
    const long long ref = integer(o, "reference", file, path, 0, n.child_count() - 1);
    if (ref != n.reference)
      bad(file, path + ".reference",
          "expected " + std::to_string(n.reference) + " (the child of the lowest-index candidate through this node), got " + std::to_string(ref));
    const json& cc = member(o, "child_candidates", file, path);
    bool cc_ok = cc.is_array() && cc.size() == n.child_candidates.size();
    for (size_t u = 0; cc_ok && u < cc.size(); ++u) {
      cc_ok = cc[u].is_array() && cc[u].size() == n.child_candidates[u].size();
      for (size_t q = 0; cc_ok && q < cc[u].size(); ++q)
        cc_ok = cc[u][q].is_number_integer() && cc[u][q].get<double>() == n.child_candidates[u][q];
    }
    if (!cc_ok) bad(file, path + ".child_candidates", "expected the candidates continuing through each child, as the candidate tree has them");
    const long long fs = integer(o, "first_segment", file, path, 1, std::max(1, n.stage));
    if (fs != n.first_segment)
      bad(file, path + ".first_segment",
          "expected " + std::to_string(n.first_segment) + " (features.window = " + std::to_string(p.window) + " at stage " +
              std::to_string(n.stage) + "), got " + std::to_string(fs));
    n.L = number(o, "L", file, path, kL);
    n.k = static_cast<int>(integer(o, "k", file, path, 1, 1000000));
    n.q_scale = number(o, "q_scale", file, path, kQ);
    // Static and oracle policies carry placeholders (mean 0, sd 1) in the training statistics.
    n.feature_mean = numbers(member(o, "feature_mean", file, path), file, path + ".feature_mean", trained ? kFeatureMean : kAny);
    n.feature_sd = numbers(member(o, "feature_sd", file, path), file, path + ".feature_sd", kFeatureSd);
    const int dims = (n.stage - n.first_segment + 1) * p.groups;
    if (static_cast<int>(n.feature_mean.size()) != dims || n.feature_sd.size() != n.feature_mean.size())
      bad(file, path + ".feature_mean", "expected " + std::to_string(dims) + " values (segments " + std::to_string(n.first_segment) + ".." +
                                            std::to_string(n.stage) + " x groups)");
    const json& tx = member(o, "train_x", file, path);
    if (!tx.is_array()) bad(file, path + ".train_x", "expected an array of rows");
    n.train_count = static_cast<int>(tx.size());
    if (trained && n.train_count < 1) bad(file, path + ".train_x", "expected at least one training point");
    n.raw_in_space = p.space != FeatureSpace::Posterior;
    if (p.space != FeatureSpace::Raw) {
      const json& pj = member(o, "projection", file, path);
      if (!pj.is_array() || pj.empty() || pj.size() > 10000)
        bad(file, path + ".projection", "expected 1..10000 rows of " + std::to_string(dims) + " values (features.space = " + to_string(p.space) + ")");
      n.projected = static_cast<int>(pj.size());
      n.projection = flat_rows(pj, n.projected, dims, file, path + ".projection", kProjection);
    } else if (o.contains("projection")) {
      bad(file, path + ".projection", "expected none with raw features (features.space absent)");
    }
    n.train_x = flat_rows(tx, n.train_count, n.space_dims(), file, path + ".train_x", kTrainX);
    n.train_q = flat_rows(member(o, "train_q", file, path), n.train_count, n.child_count(), file, path + ".train_q", kQ);
    if (trained) {
      // q_scale is the mean training Q of the reference child (rows carry 7 digits).
      double m = 0;
      for (int t = 0; t < n.train_count; ++t) m += n.train_q[static_cast<size_t>(t) * n.child_count() + n.reference] / n.train_count;
      if (!(std::abs(n.q_scale - m) <= 1e-6 * m + 1e-300))
        bad(file, path + ".q_scale",
            "expected the mean training Q of the reference child, " + num(m, 7) + ", got " + num(n.q_scale, 7));
    }
    p.nodes.push_back(std::move(n));
  }
  if (j.contains("meta")) p.meta_json = j["meta"].dump();
  return p;
}

Policy load_policy(const std::string& path) {
  return parse_policy(read_input_file(path, path), path);  // a regular file within AREABENCH_MAX_INPUT_MB
}

std::vector<CtdSample> read_ctd_csv(const std::string& path) {
  std::istringstream in(read_input_file(path, path));  // a regular file within AREABENCH_MAX_INPUT_MB
  std::string line;
  int lineno = 0, ir = -1, iz = -1, ic = -1, ncol = 0;
  std::vector<CtdSample> out;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(l);
    while (std::getline(ls, cell, ',')) {
      const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    return cells;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split(line);
    if (ir < 0) {
      for (int c = 0; c < static_cast<int>(cells.size()); ++c) {
        if (cells[c] == "r_m") ir = c;
        if (cells[c] == "z_m") iz = c;
        if (cells[c] == "c_m_s") ic = c;
      }
      if (ir < 0 || iz < 0 || ic < 0) throw InputError(path, "line " + std::to_string(lineno), "expected a header naming the columns r_m, z_m, c_m_s");
      ncol = static_cast<int>(cells.size());
      continue;
    }
    if (static_cast<int>(cells.size()) < ncol) throw InputError(path, "line " + std::to_string(lineno), "expected " + std::to_string(ncol) + " columns");
    CtdSample s;
    const int cols[3] = {ir, iz, ic};
    double* dst[3] = {&s.r_m, &s.z_m, &s.c_m_s};
    static const char* const names[3] = {"r_m", "z_m", "c_m_s"};
    for (int q = 0; q < 3; ++q) {
      // Decimal numbers only (no hex, no "inf"/"nan", no leading '+').
      const std::string& t = cells[cols[q]];
      double v = 0;
      const auto res = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
      const std::string where = "line " + std::to_string(lineno) + " column " + std::to_string(cols[q] + 1) + " (" + names[q] + ")";
      if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size() || !std::isfinite(v))
        throw InputError(path, where, "expected a finite decimal number, got '" + t + "'");
      *dst[q] = v;
    }
    const std::string line_at = "line " + std::to_string(lineno);
    if (!(s.c_m_s >= kCtdMinSpeed && s.c_m_s <= kCtdMaxSpeed))
      throw InputError(path, line_at + " (c_m_s)",
                       "expected a sound speed in [" + num(kCtdMinSpeed, 6) + ", " + num(kCtdMaxSpeed, 6) + "] m/s (sea water, in m/s), got " +
                           num(s.c_m_s, 6));
    if (!(s.z_m >= 0 && s.z_m <= 11000)) throw InputError(path, line_at + " (z_m)", "expected a depth in [0, 11000] m, got " + num(s.z_m, 6));
    if (!(s.r_m >= 0 && s.r_m <= 1e7)) throw InputError(path, line_at + " (r_m)", "expected a range in [0, 1e7] m, got " + num(s.r_m, 6));
    if (!out.empty() && !(s.r_m > out.back().r_m))
      throw InputError(path, line_at + " (r_m)",
                       "expected samples in flight order, range strictly increasing; got " + num(s.r_m, 6) + " m after " + num(out.back().r_m, 6) +
                           " m (a repeated row or a reversed log)");
    out.push_back(s);
  }
  if (ir < 0) throw InputError(path, "(header)", "expected a header naming the columns r_m, z_m, c_m_s");
  if (out.empty())
    throw InputError(path, "(rows)", "expected at least one sample after the header (at the start of the mission, give no --data)");
  return out;
}

}  // namespace areabench::routing
