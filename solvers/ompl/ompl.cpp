// OMPL graph search on the (r, z) section (OMPL 1.5): PRM*, LazyPRM*, BIT* or FMT* by name.
//
// State space: (r, z) in metres, a RealVectorStateSpace. States are sampled on the waypoint
// ranges r = k·Δr only (k = 1..N, z uniform over the waypoint's depth bounds), and a motion is
// valid only between consecutive waypoint ranges (forward range progress of exactly one stage,
// checked in either order because PRM roadmaps are undirected), within the pitch limit, the depth
// bounds and the seabed clearance (areabench::segment_feasible). The goal is any state at the
// maximum range. Restricting states to the stage ranges makes every start-goal path have exactly
// N motions, so the additive motion cost
//     cost(motion) = C - R(motion),   C = shift_factor · max R over probe segments (see below),
// orders paths exactly as the total isolated reduction Σ R (0-step look-back, Ch. 7.3.2: each
// motion's gain given no other data), and it is non-negative as the asymptotically optimal
// planners require. R is the shared objective's incremental evaluator with only that segment
// pushed (so the objective counts it). C is computed before planning from the horizontal segments
// at every graph level of every stage; a motion whose R exceeds C (unlikely with shift_factor 2)
// gets cost 0 and is counted in stats["cost_clamps"].
// Distance: |Δz| + D·φ with D the depth range and φ = |Δk| for different stages, 2 for distinct
// states of the same stage (a metric), so nearest neighbours are states of the adjacent stages
// and same-stage states (never joinable) come last. At high sample densities the k-nearest
// roadmap only joins depth-near states, so large depth changes per stage need few samples per
// stage: that is a property of these planners on this problem, not a bug.
//
// Determinism: OMPL's global seed (ompl::RNG::setSeed) can be set once per process, so it is set
// once from the first solve's seed; all sampling here uses this solver's own generator seeded
// from SolveOptions::seed, the planners run single-threaded to a sample/batch count (PRM* grows
// its roadmap by a fixed number of milestones), and the returned path is extracted from the
// planner's roadmap or tree by a deterministic dynamic program (best Σ R over stage-ordered
// edges). Nearest neighbours are brute force (NearestNeighborsLinear) for PRM*, LazyPRM* and FMT*:
// OMPL's default GNAT picks pivots with the global RNG, which made FMT*'s tree differ between
// runs with the same seed (BIT* keeps GNAT; its results repeated in the tests).
// Same seed and same counts give the same path, unless the time limit stops the planner
// first (stats["stopped_by_time"] = 1). The path is then resampled at r = k·Δr (linear in r),
// repaired to feasibility if needed, and scored by the shared objective. The yoyo graph path is
// scored first, so a feasible incumbent exists under any budget; the roadmap path is returned only
// when it beats it (stats["roadmap_path_value"] is its own score either way).
#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <random>
#include <unordered_map>

#include "areabench/solvers/baselines.hpp"
#include "areabench/solvers/continuous_path.hpp"
#include "areabench/solvers/ompl.hpp"
#include "areabench/solvers/path_solver.hpp"

namespace areabench::solvers {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

double r_of(const ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values[0]; }
double z_of(const ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values[1]; }
void set_rz(ob::State* s, double r, double z) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  v->values[0] = r;
  v->values[1] = z;
}

// What every OMPL callback needs: the geometry, the seeded generator and the cost model.
struct Model {
  const PathGeometry* geo = nullptr;
  SolveContext* ctx = nullptr;
  IncrementalPathEvaluator* ev = nullptr;
  double sign = 1;      // +1: the objective is maximized
  double shift = 0;     // C, objective units
  double depth_range = 1;
  unsigned goal_samples = 1;  // goal states offered at the maximum range
  mutable std::mt19937_64 rng;
  mutable long long clamps = 0;
  mutable std::unordered_map<std::string, double> gains;  // key: the 4 doubles' bytes

  int stage(double r) const { return static_cast<int>(std::lround(r / geo->dr())); }
  bool on_stage(double r) const { return std::abs(r - stage(r) * geo->dr()) <= 1e-6; }
  double sample_z(int k) const {
    std::uniform_real_distribution<double> u(geo->lower(k), std::max(geo->lower(k), geo->upper(k)));
    return u(rng);
  }
  bool valid_state(double r, double z) const {
    if (!on_stage(r)) return false;
    const int k = stage(r);
    if (k == 0) return std::abs(z - geo->z0()) <= 1e-6;
    return k <= geo->stages() && z >= geo->lower(k) - 1e-9 && z <= geo->upper(k) + 1e-9;
  }
  // One stage forward (in either argument order), pitch, bounds, clearance.
  bool valid_motion(double ra, double za, double rb, double zb) const {
    if (ra > rb) std::swap(ra, rb), std::swap(za, zb);
    if (!valid_state(ra, za) || !valid_state(rb, zb) || stage(rb) != stage(ra) + 1) return false;
    return segment_feasible(geo->instance(), stage(ra) * geo->dr(), za, stage(rb) * geo->dr(), zb, nullptr);
  }
  // Isolated gain of the segment (lower range first), objective units, maximization sense.
  double gain(double ra, double za, double rb, double zb) const {
    if (ra > rb) std::swap(ra, rb), std::swap(za, zb);
    const double key_v[4] = {ra, za, rb, zb};
    std::string key(reinterpret_cast<const char*>(key_v), sizeof key_v);
    auto it = gains.find(key);
    if (it != gains.end()) return it->second;
    ev->clear();
    const double g = sign * ev->push(ra, za, rb, zb);
    ev->clear();
    gains.emplace(std::move(key), g);
    return g;
  }
};

class StageSampler : public ob::StateSampler {
 public:
  StageSampler(const ob::StateSpace* space, const Model& m) : ob::StateSampler(space), m_(m) {}
  void sampleUniform(ob::State* s) override {
    std::uniform_int_distribution<int> k(1, m_.geo->stages());
    const int kk = k(m_.rng);
    set_rz(s, kk * m_.geo->dr(), m_.sample_z(kk));
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double d) override {
    const int k = std::max(1, m_.stage(r_of(near)));
    std::uniform_real_distribution<double> u(-d, d);
    const double z = std::clamp(z_of(near) + u(m_.rng), m_.geo->lower(k), std::max(m_.geo->lower(k), m_.geo->upper(k)));
    set_rz(s, k * m_.geo->dr(), z);
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double sd) override {
    const int k = std::max(1, m_.stage(r_of(mean)));
    std::normal_distribution<double> n(0.0, sd);
    const double z = std::clamp(z_of(mean) + n(m_.rng), m_.geo->lower(k), std::max(m_.geo->lower(k), m_.geo->upper(k)));
    set_rz(s, k * m_.geo->dr(), z);
  }

 private:
  const Model& m_;
};

class StageSpace : public ob::RealVectorStateSpace {
 public:
  explicit StageSpace(const Model& m) : ob::RealVectorStateSpace(2), m_(m) {}
  double distance(const ob::State* a, const ob::State* b) const override {
    const double dz = std::abs(z_of(a) - z_of(b));
    const int dk = std::abs(m_.stage(r_of(a)) - m_.stage(r_of(b)));
    const double phi = dk > 0 ? dk : (dz > 0 ? 2.0 : 0.0);
    return dz + m_.depth_range * phi;
  }
  ob::StateSamplerPtr allocDefaultStateSampler() const override { return std::make_shared<StageSampler>(this, m_); }

 private:
  const Model& m_;
};

class Validity : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const Model& m) : ob::StateValidityChecker(si), m_(m) {}
  bool isValid(const ob::State* s) const override { return m_.valid_state(r_of(s), z_of(s)); }

 private:
  const Model& m_;
};

class Motions : public ob::MotionValidator {
 public:
  Motions(const ob::SpaceInformationPtr& si, const Model& m) : ob::MotionValidator(si), m_(m) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = m_.valid_motion(r_of(a), z_of(a), r_of(b), z_of(b));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last) const override {
    const bool ok = checkMotion(a, b);
    if (!ok) {
      if (last.first) si_->copyState(last.first, a);
      last.second = 0.0;
    }
    return ok;
  }

 private:
  const Model& m_;
};

class Reduction : public ob::OptimizationObjective {
 public:
  Reduction(const ob::SpaceInformationPtr& si, const Model& m) : ob::OptimizationObjective(si), m_(m) {
    description_ = "shift minus isolated segment reduction (0-step look-back)";
    setCostThreshold(ob::Cost(-1.0));  // never satisfied: planners run to their sample/batch count
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    if (!m_.valid_motion(r_of(a), z_of(a), r_of(b), z_of(b))) return ob::Cost(10.0 * m_.shift);
    const double c = m_.shift - m_.gain(r_of(a), z_of(a), r_of(b), z_of(b));
    if (c < 0) ++m_.clamps;
    return ob::Cost(std::max(0.0, c));
  }

 private:
  const Model& m_;
};

class MaxRangeGoal : public ob::GoalSampleableRegion {
 public:
  MaxRangeGoal(const ob::SpaceInformationPtr& si, const Model& m) : ob::GoalSampleableRegion(si), m_(m) {
    setThreshold(1e-6);
  }
  double distanceGoal(const ob::State* s) const override {
    return std::abs(m_.geo->stages() * m_.geo->dr() - r_of(s));
  }
  void sampleGoal(ob::State* s) const override {
    const int N = m_.geo->stages();
    set_rz(s, N * m_.geo->dr(), m_.sample_z(N));
  }
  // Finite: BIT* and LazyPRM* draw every goal sample the region offers before they start.
  unsigned int maxSampleCount() const override { return m_.goal_samples; }

 private:
  const Model& m_;
};

// PRM* whose roadmap can be grown by a fixed number of milestones from outside, with brute-force
// neighbours (setNearestNeighbors<> would leave the distance function unset in setup()).
class GrowablePrmStar : public og::PRM {
 public:
  explicit GrowablePrmStar(const ob::SpaceInformationPtr& si) : og::PRM(si, true) {
    setName("PRMstar");
    nn_ = std::make_shared<ompl::NearestNeighborsLinear<Vertex>>();
    nn_->setDistanceFunction([this](const Vertex a, const Vertex b) { return distanceFunction(a, b); });
  }
  void add_start(const ob::State* s) { addMilestone(si_->cloneState(s)); }
};

// LazyPRM* (LazyPRM with the k* connection rule) with brute-force neighbours.
class LinearLazyPrmStar : public og::LazyPRM {
 public:
  explicit LinearLazyPrmStar(const ob::SpaceInformationPtr& si) : og::LazyPRM(si, true) {
    setName("LazyPRMstar");
    nn_ = std::make_shared<ompl::NearestNeighborsLinear<Vertex>>();
    nn_->setDistanceFunction([this](const Vertex a, const Vertex b) { return distanceFunction(a, b); });
  }
};

// FMT* whose destructor frees each state once: OMPL 1.5.2's FMT::freeMemory frees every entry
// that its neighbour structure lists, and on these roadmaps (more than ~50 samples) the list
// holds some motions twice (a double free seen under valgrind, with any metric).
class SafeFmt : public og::FMT {
 public:
  using og::FMT::FMT;
  void use_linear_neighbours() { nn_ = std::make_shared<ompl::NearestNeighborsLinear<Motion*>>(); }
  ~SafeFmt() override {
    if (!nn_) return;
    std::vector<Motion*> all;
    nn_->list(all);
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    for (Motion* mo : all) {
      si_->freeState(mo->getState());
      delete mo;
    }
    nn_->clear();
  }
};

// Best Σ gain over stage-ordered edges of the planner's graph; depths z0..zN, empty if none.
std::vector<double> best_roadmap_path(const ob::PlannerData& pd, const Model& m) {
  const unsigned nv = pd.numVertices();
  const int N = m.geo->stages();
  std::vector<std::vector<unsigned>> by_stage(N + 1);
  std::vector<int> stage(nv, -1);
  for (unsigned i = 0; i < nv; ++i) {
    const ob::State* s = pd.getVertex(i).getState();
    if (!s || !m.valid_state(r_of(s), z_of(s))) continue;
    stage[i] = m.stage(r_of(s));
    by_stage.at(stage.at(i)).push_back(i);
  }
  std::vector<std::vector<unsigned>> fwd(nv);  // undirected edges, oriented by increasing stage
  for (unsigned i = 0; i < nv; ++i) {
    std::vector<unsigned> out;
    pd.getEdges(i, out);
    for (unsigned j : out) {
      if (stage.at(i) < 0 || stage.at(j) < 0) continue;
      if (stage.at(j) == stage.at(i) + 1) fwd.at(i).push_back(j);
      else if (stage.at(i) == stage.at(j) + 1) fwd.at(j).push_back(i);
    }
  }
  const double ninf = -std::numeric_limits<double>::infinity();
  std::vector<double> best(nv, ninf);
  std::vector<int> pred(nv, -1);
  for (unsigned i : by_stage[0]) best[i] = 0;
  for (int k = 0; k < N; ++k)
    for (unsigned u : by_stage[k]) {
      if (best[u] == ninf) continue;
      auto& out = fwd[u];
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      const ob::State* a = pd.getVertex(u).getState();
      for (unsigned v : out) {
        const ob::State* b = pd.getVertex(v).getState();
        if (!m.valid_motion(r_of(a), z_of(a), r_of(b), z_of(b))) continue;  // LazyPRM* edges are unchecked
        const double c = best[u] + m.gain(r_of(a), z_of(a), r_of(b), z_of(b));
        if (c > best[v]) best[v] = c, pred[v] = static_cast<int>(u);
      }
    }
  int last = -1;
  for (unsigned v : by_stage[N])
    if (best[v] > ninf && (last < 0 || best[v] > best[last])) last = static_cast<int>(v);
  if (last < 0) return {};
  std::vector<double> z(N + 1);
  for (int v = last; v >= 0; v = pred[v]) z[stage[v]] = z_of(pd.getVertex(v).getState());
  return z;
}

// Linear interpolation in r of a polyline (r_i, z_i) at r = k·Δr; the points are first made
// strictly increasing in r (a later point at a range already passed is dropped).
std::vector<double> resample(std::vector<std::pair<double, double>> pts, const PathGeometry& geo) {
  std::vector<std::pair<double, double>> mono;
  for (const auto& p : pts)
    if (mono.empty() || p.first > mono.back().first + 1e-9) mono.push_back(p);
  std::vector<double> z(geo.stages() + 1, geo.z0());
  if (mono.size() < 2) return z;
  size_t j = 0;
  for (int k = 0; k <= geo.stages(); ++k) {
    const double r = k * geo.dr();
    while (j + 2 < mono.size() && mono[j + 1].first < r) ++j;
    const auto& a = mono[j];
    const auto& b = mono[j + 1];
    const double t = std::clamp((r - a.first) / (b.first - a.first), 0.0, 1.0);
    z[k] = a.second + t * (b.second - a.second);
  }
  return z;
}

std::once_flag g_seed_once;

class OmplSolver : public Solver {
 public:
  explicit OmplSolver(const OmplOptions& o)
      : planner_(o.planner), samples_(o.samples), batches_(o.batches), time_s_(o.time), shift_factor_(o.shift_factor),
        fmt_radius_(o.fmt_radius) {}
  std::string name() const override { return "ompl"; }
  bool supports(const Problem& p) const override { return as_path_problem(p, DecisionSpace::ContinuousDepths) != nullptr; }

  SolveSummary solve(Problem& p, const SolveOptions& o) override {
    PathProblem* pp = as_path_problem(p, DecisionSpace::ContinuousDepths);
    if (!pp) return unsupported(p, o, "ompl needs a path problem with continuous depths");
    auto ev = p.objective().incremental();
    if (!ev) return unsupported(p, o, "ompl needs an objective with an incremental (per-segment) form");
    return guarded(p, o, [&](SolveContext& ctx) { return run(*pp, o, ctx, *ev); });
  }

 private:
  SolveSummary run(PathProblem& pp, const SolveOptions& o, SolveContext& ctx, IncrementalPathEvaluator& ev) {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    std::call_once(g_seed_once, [&] { ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(o.seed % 4294967291ULL) + 1); });
    const PathGeometry geo(pp.instance());
    const PathGraph& g = pp.graph();
    const int N = geo.stages();
    Model m;
    m.geo = &geo;
    m.ctx = &ctx;
    m.ev = &ev;
    m.sign = pp.objective().sense() == Sense::Maximize ? 1.0 : -1.0;
    m.rng.seed(o.seed);
    const Auv& auv = pp.instance().auv;
    const double zlo = std::min(auv.depth_min_m, geo.z0()), zhi = std::max(auv.depth_max_m, geo.z0());
    m.depth_range = std::max(1.0, zhi - zlo);
    m.goal_samples = static_cast<unsigned>(std::max<long long>(1, samples_ / std::max(1, N)));
    // A feasible incumbent first (the yoyo graph path), so a tiny budget still returns a path.
    offer_path(ctx, yoyo_path(g));
    // Cost shift C from horizontal probes at every level of every stage.
    double gmax = 0;
    for (int k = 0; k < N && !ctx.out_of_budget(); ++k)
      for (double z : g.levels_m()) {
        const double za = k == 0 ? geo.z0() : z;
        if (m.valid_motion(k * geo.dr(), za, (k + 1) * geo.dr(), z))
          gmax = std::max(gmax, m.gain(k * geo.dr(), za, (k + 1) * geo.dr(), z));
      }
    m.shift = shift_factor_ * std::max(gmax, 1e-12);

    auto space = std::make_shared<StageSpace>(m);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, 0.0);
    bounds.setHigh(0, N * geo.dr());
    bounds.setLow(1, zlo);
    bounds.setHigh(1, zhi);
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<Validity>(si, m));
    auto motions = std::make_shared<Motions>(si, m);
    si->setMotionValidator(motions);
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space);
    start[0] = 0.0;
    start[1] = geo.z0();
    pdef->addStartState(start);
    pdef->setGoal(std::make_shared<MaxRangeGoal>(si, m));
    pdef->setOptimizationObjective(std::make_shared<Reduction>(si, m));

    const double t_end = std::min(o.budget.time_limit_s, ctx.elapsed_s() + time_s_);
    bool by_time = false;
    auto stop_time = [&] {
      if (ctx.elapsed_s() >= t_end || ctx.out_of_budget()) by_time = true;
      return by_time;
    };
    ob::PlannerData pd(si);
    std::string note;
    if (planner_ == "PRMstar") {
      auto pl = std::make_shared<GrowablePrmStar>(si);
      pl->setProblemDefinition(pdef);
      pl->setup();
      pl->add_start(start.get());
      const unsigned long target = static_cast<unsigned long>(samples_) + 1;
      pl->growRoadmap(ob::PlannerTerminationCondition([&] { return stop_time() || pl->milestoneCount() >= target; }));
      pl->getPlannerData(pd);
      pd.decoupleFromPlanner();  // the planner (and its states) dies with this block
      note = std::to_string(pl->milestoneCount()) + " milestones";
    } else if (planner_ == "LazyPRMstar") {
      auto pl = std::make_shared<LinearLazyPrmStar>(si);
      pl->setProblemDefinition(pdef);
      pl->setup();
      const unsigned long target = static_cast<unsigned long>(samples_) + 1;
      pl->solve(ob::PlannerTerminationCondition([&] { return stop_time() || pl->milestoneCount() >= target; }));
      pl->getPlannerData(pd);
      pd.decoupleFromPlanner();  // the planner (and its states) dies with this block
      note = std::to_string(pl->milestoneCount()) + " milestones";
    } else if (planner_ == "BITstar") {
      auto pl = std::make_shared<og::BITstar>(si);  // keeps GNAT: libompl exports no other choice for BIT*
      pl->setSamplesPerBatch(static_cast<unsigned>(samples_));
      pl->setProblemDefinition(pdef);
      pl->setup();
      const unsigned batches = static_cast<unsigned>(batches_);
      pl->solve(ob::PlannerTerminationCondition([&] { return stop_time() || pl->numBatches() > batches; }));
      pl->getPlannerData(pd);
      pd.decoupleFromPlanner();  // the planner (and its states) dies with this block
      note = std::to_string(pl->numBatches()) + " batches, " + std::to_string(pl->numIterations()) + " iterations";
    } else {
      auto pl = std::make_shared<SafeFmt>(si);
      pl->use_linear_neighbours();
      pl->setNumSamples(static_cast<unsigned>(samples_));
      // FMT* joins x only to open-set states in x's own k-nearest list, which on this stage
      // lattice (a stage's states compete with both neighbouring stages) rarely holds the start
      // with OMPL's default k; radius_multiplier widens k (k grows with its square).
      pl->setRadiusMultiplier(fmt_radius_);
      pl->setProblemDefinition(pdef);
      pl->setup();
      pl->solve(ob::PlannerTerminationCondition([&] { return stop_time(); }));
      pl->getPlannerData(pd);
      pd.decoupleFromPlanner();  // the planner (and its states) dies with this block
      note = std::to_string(samples_) + " samples";
    }
    std::vector<double> z = best_roadmap_path(pd, m);
    std::string how = "roadmap path";
    if (!z.empty()) {
      std::vector<std::pair<double, double>> pts;
      for (int k = 0; k <= N; ++k) pts.emplace_back(k * geo.dr(), z[k]);
      z = resample(pts, geo);
      if (!geo.feasible(z)) {
        geo.repair(z);
        how = "roadmap path, repaired";
      }
      if (!geo.feasible(z)) z.clear();
    }
    if (z.empty()) how = "no start-goal path in the planner's graph; yoyo fallback";
    double roadmap_value = std::numeric_limits<double>::quiet_NaN();
    if (!z.empty() && !(ctx.options().budget.max_evaluations >= 0 && ctx.out_of_budget())) {
      const double yoyo_value = ctx.best_value();
      roadmap_value = offer_path(ctx, z);
      if (!ctx.better(roadmap_value, yoyo_value)) how += " (worse than the yoyo start, which is returned)";
    }
    const bool timed_out = ctx.out_of_budget();
    SolveSummary s = ctx.finish(timed_out ? SolveStatus::Timeout : SolveStatus::Feasible,
                                planner_ + ": " + note + "; " + how + (by_time ? " (stopped by the time limit)" : ""));
    s.stats["roadmap_vertices"] = pd.numVertices();
    s.stats["roadmap_edges"] = pd.numEdges();
    s.stats["cost_shift"] = m.shift;
    s.stats["cost_clamps"] = static_cast<double>(m.clamps);
    s.stats["segment_gains_computed"] = static_cast<double>(m.gains.size());
    s.stats["stopped_by_time"] = by_time ? 1.0 : 0.0;
    s.stats["found_roadmap_path"] = how.rfind("roadmap", 0) == 0 ? 1.0 : 0.0;
    if (std::isfinite(roadmap_value)) s.stats["roadmap_path_value"] = roadmap_value;
    return s;
  }

  std::string planner_;
  long long samples_, batches_;
  double time_s_, shift_factor_, fmt_radius_;
};

}  // namespace

std::unique_ptr<Solver> make_ompl(const OmplOptions& o) { return std::make_unique<OmplSolver>(o); }

}  // namespace areabench::solvers
