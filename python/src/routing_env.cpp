// areabench.RoutingEnv: the adaptive_routing problem as an environment (python/README.md). A
// vehicle flies a candidate tree (base path + branches, thesis Fig. 7-15) on one truth of the
// problem's truth streams (under its seeding; test by default): reset(t, stream) flies to the first
// decision node, step(z) flies to the next
// waypoint z and on to the next decision node; the observations are the CTD samples measured so
// far (AdaptiveRoutingProblem::measure_path: the values the problem's own simulation measures),
// the cost at the end is the problem's terminal cost of the candidate flown on that truth
// (AdaptiveRoutingProblem::simulate_truths), on the test stream the number the test evaluation of
// kernel_q uses.
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "areabench/errors.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/routing/policy.hpp"
#include "areabench/solvers/routing_train.hpp"
#include "bindings.hpp"

namespace areabench::python {

namespace {

bool same_depth(double a, double b) { return std::abs(a - b) <= 1e-6; }

struct PyRoutingEnv {
  std::shared_ptr<PyProblem> owner;  // keeps the problem alive
  AdaptiveRoutingProblem* problem = nullptr;
  std::vector<std::vector<double>> candidates;  // z0..zN each; [0] the base path
  std::string base_source;
  std::mutex mutex;
  // Episode.
  int truth = -1;
  TruthStream stream = TruthStream::Test;
  int stage = 0;                          // waypoints flown after z0
  std::vector<int> live;                  // candidates whose z0..z_stage match the path flown
  std::vector<routing::CtdSample> track;  // the samples of a live candidate (prefix shared)
  size_t seen = 0;                        // samples observed so far
  bool done = true;
  double cost = std::nan("");  // the terminal cost once done

  // The terminal cost of the (only) live candidate on this truth.
  void conclude() {
    const RoutingSimulation s = problem->simulate_truths({candidates[live.front()]}, 1, stream, truth, 1);
    cost = s.cost.front();
  }

  int stages() const { return static_cast<int>(candidates.front().size()) - 1; }

  // Distinct next depths of the live candidates, in candidate order.
  std::vector<double> choices() const {
    std::vector<double> z;
    if (stage >= stages()) return z;
    for (int c : live) {
      const double v = candidates[c][stage + 1];
      bool dup = false;
      for (double w : z) dup |= same_depth(v, w);
      if (!dup) z.push_back(v);
    }
    return z;
  }

  // Samples of segments 1..stage (segment s: ranges [(s-1)Δr, sΔr), the last waypoint's sample
  // in segment N), a prefix of the track in flight order.
  size_t samples_through(int k) const {
    const double dr = problem->instance().graph.stage_spacing_m;
    const int N = stages();
    size_t n = 0;
    while (n < track.size()) {
      const int s = std::clamp(static_cast<int>(std::floor(track[n].r_m / dr + 1e-9)) + 1, 1, N);
      if (s > k) break;
      ++n;
    }
    return k >= N ? track.size() : n;
  }

  // Flies on while the next waypoint is not a choice (one distinct next depth).
  void advance() {
    while (stage < stages() && choices().size() == 1) fly(choices().front());
    if (stage >= stages()) done = true;
  }

  void fly(double z) {
    std::vector<int> keep;
    for (int c : live)
      if (same_depth(candidates[c][stage + 1], z)) keep.push_back(c);
    live = keep;
    ++stage;
  }
};

py::dict observation(PyRoutingEnv& e) {
  const size_t n = e.samples_through(e.stage);
  py::array_t<double> all({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  auto a = all.mutable_unchecked<2>();
  for (size_t i = 0; i < n; ++i) a(i, 0) = e.track[i].r_m, a(i, 1) = e.track[i].z_m, a(i, 2) = e.track[i].c_m_s;
  std::vector<double> path(e.candidates[e.live.front()].begin(), e.candidates[e.live.front()].begin() + e.stage + 1);
  py::dict d;
  d["truth"] = e.truth;
  d["stream"] = to_string(e.stream);
  d["stage"] = e.stage;
  d["path_m"] = path;
  d["samples"] = all;  // (n, 3): r_m, z_m, c_m_s of every sample so far, in flight order
  d["new_samples"] = static_cast<long long>(n - e.seen);
  d["choices_m"] = e.choices();  // next waypoints the tree allows (empty when done)
  d["candidates"] = e.live;      // indices of the candidates still possible
  e.seen = n;
  return d;
}

}  // namespace

void bind_routing(py::module_& m) {
  py::class_<PyRoutingEnv, std::shared_ptr<PyRoutingEnv>>(m, "_RoutingEnv")
      .def(py::init([](std::shared_ptr<PyProblem> p, const py::object& candidates, const py::object& policy) {
             auto e = std::make_shared<PyRoutingEnv>();
             e->problem = dynamic_cast<AdaptiveRoutingProblem*>(p->problem.get());
             if (!e->problem)
               throw InputError("(RoutingEnv)", "problem", "the adaptive_routing problem, got " + p->problem->name());
             e->owner = p;
             if (!candidates.is_none()) {
               for (const auto& c : candidates) e->candidates.push_back(vector_arg(c, "candidates"));
               e->base_source = "given";
             } else if (!policy.is_none()) {
               const std::string text = policy.cast<std::string>();
               py::gil_scoped_release release;
               e->candidates = routing::parse_policy(text, "(policy)").candidates;
               e->base_source = "policy";
             } else {
               // The tree the routing solvers build with their default parameters (kernel_q's).
               py::gil_scoped_release release;
               std::lock_guard<std::mutex> lock(p->mutex);
               SolveOptions so;
               SolveContext ctx(*e->problem, so);
               const solvers::RoutingTrainOptions o;
               solvers::RoutingTree t = solvers::build_tree(ctx, *e->problem, o);
               e->candidates = std::move(t.candidates);
               e->base_source = t.base_source;
             }
             if (e->candidates.empty()) throw InputError("(RoutingEnv)", "candidates", "at least one candidate path");
             e->problem->check_candidates(e->candidates);
             return e;
           }),
           py::arg("problem"), py::arg("candidates"), py::arg("policy"))
      .def_property_readonly("candidates", [](const PyRoutingEnv& e) { return e.candidates; })
      .def_property_readonly("base_source", [](const PyRoutingEnv& e) { return e.base_source; })
      .def_property_readonly("test_truths", [](const PyRoutingEnv& e) { return e.problem->test_truths(); })
      .def_property_readonly("unit", [](const PyRoutingEnv& e) { return e.problem->unit(); })
      .def_property_readonly("done", [](const PyRoutingEnv& e) { return e.done; })
      .def_property_readonly("cost",
                             [](const PyRoutingEnv& e) -> py::object {
                               if (!e.done || e.truth < 0) return py::none();
                               return py::float_(e.cost);
                             })
      .def(
          "reset",
          [](PyRoutingEnv& e, int truth, const std::string& stream) {
            if (truth < 0) throw InputError("(RoutingEnv)", "truth", "a truth index >= 0");
            TruthStream st;
            if (stream == "test")
              st = TruthStream::Test;
            else if (stream == "train")
              st = TruthStream::Train;
            else if (stream == "validation")
              st = TruthStream::Validation;
            else
              throw InputError("(RoutingEnv)", "stream", "test, train or validation, got '" + stream + "'");
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(e.mutex);
              e.truth = truth;
              e.stream = st;
              e.stage = 0;
              e.seen = 0;
              e.done = false;
              e.live.clear();
              for (size_t c = 0; c < e.candidates.size(); ++c) e.live.push_back(static_cast<int>(c));
              e.cost = std::nan("");
              e.track = e.problem->measure_path(e.candidates.front(), truth, st);
              e.advance();
              if (e.done) e.conclude();
            }
            return observation(e);
          },
          py::arg("truth"), py::arg("stream") = "test")
      .def(
          "step",
          [](PyRoutingEnv& e, double z) {
            double cost = 0;
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(e.mutex);
              if (e.truth < 0 || e.done) throw std::logic_error("RoutingEnv.step: call reset(truth) first (the episode is over)");
              bool allowed = false;
              std::string list;
              for (double c : e.choices()) {
                allowed |= same_depth(c, z);
                list += (list.empty() ? "" : ", ") + std::to_string(c);
              }
              if (!allowed)
                throw InputError("(RoutingEnv)", "step",
                                 "one of the next waypoints of the tree (" + list + " m), got " + std::to_string(z));
              e.fly(z);
              // The samples so far belong to every live candidate (a segment's samples depend on its
              // two waypoints only): re-measure along one of them.
              e.track = e.problem->measure_path(e.candidates[e.live.front()], e.truth, e.stream);
              e.advance();
              if (e.done) {
                e.conclude();
                cost = e.cost;
              }
            }
            return py::make_tuple(observation(e), cost, e.done);
          },
          py::arg("z"));
}

}  // namespace areabench::python
