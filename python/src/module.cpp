// The compiled half of the Python package areabench (python/README.md): instances, problems,
// evaluation and solving through the same library code as the `areabench` command. The package's
// __init__.py adds the keyword-argument conveniences and turns JSON text into dicts.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/objective.hpp"
#include "areabench/plugin.hpp"
#include "areabench/problem.hpp"
#include "areabench/problems/adaptive_routing.hpp"
#include "areabench/protocol.hpp"
#include "areabench/registry.hpp"
#include "areabench/runner/solve_json.hpp"
#include "areabench/solver.hpp"
#include "areabench/version.hpp"
#include "bindings.hpp"

namespace py = pybind11;
using json = nlohmann::json;

namespace areabench::python {

PyObject* g_error = nullptr;
PyObject* g_input = nullptr;
PyObject* g_infeasible = nullptr;
PyObject* g_numerical = nullptr;
PyObject* g_budget = nullptr;

namespace {

py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// A Field2D as a (depths, ranges) array: rows are depths, columns ranges (the CLI's --maps grid).
py::array_t<double> field_array(const Field2D& f) {
  const py::ssize_t nz = f.z.size(), nr = f.r.size();
  py::array_t<double> a({nz, nr});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t iz = 0; iz < nz; ++iz)
    for (py::ssize_t ir = 0; ir < nr; ++ir) m(iz, ir) = f.v(ir, iz);
  return a;
}

py::array_t<double> curve_array(const Curve& c) {
  py::array_t<double> a({static_cast<py::ssize_t>(c.pts.size()), py::ssize_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (size_t i = 0; i < c.pts.size(); ++i) m(i, 0) = c.pts[i].first, m(i, 1) = c.pts[i].second;
  return a;
}

// The path graph as arrays: node i has stage, level, range_m, depth_m; arcs (from, to) node ids,
// including the arcs into the artificial end node (the last node).
py::dict graph_dict(const PathGraph& g) {
  const auto& nodes = g.nodes();
  const py::ssize_t n = static_cast<py::ssize_t>(nodes.size());
  py::array_t<int> stage(n), level(n);
  py::array_t<double> range(n), depth(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    stage.mutable_at(i) = nodes[i].stage;
    level.mutable_at(i) = nodes[i].level;
    range.mutable_at(i) = nodes[i].range_m;
    depth.mutable_at(i) = nodes[i].depth_m;
  }
  py::array_t<int> arcs({static_cast<py::ssize_t>(g.arc_count()), py::ssize_t{2}});
  auto a = arcs.mutable_unchecked<2>();
  py::ssize_t k = 0;
  for (int i = 0; i < g.node_count(); ++i)
    for (int j : g.successors(i)) a(k, 0) = i, a(k, 1) = j, ++k;
  if (k != arcs.shape(0)) throw std::logic_error("graph: arc count mismatch");
  py::list per_stage;  // depth levels (m) reachable at each stage k = 0..N
  for (int s = 0; s <= g.stages(); ++s) {
    std::vector<double> z;
    for (int id : g.stage_nodes(s)) z.push_back(nodes[id].depth_m);
    per_stage.append(to_array(z));
  }
  py::dict d;
  d["nodes"] = g.node_count();
  d["arcs"] = arcs;
  d["arc_count"] = g.arc_count();
  d["paths"] = py::int_(py::str(g.path_count().str()));  // exact, arbitrary precision
  d["stages"] = g.stages();
  d["levels_m"] = to_array(g.levels_m());
  d["stage_levels_m"] = per_stage;
  d["stage_spacing_m"] = g.stage_spacing();
  d["max_step_m"] = g.max_step_m();
  d["start_depth_m"] = g.start_depth();
  d["node_stage"] = stage;
  d["node_level"] = level;
  d["node_range_m"] = range;
  d["node_depth_m"] = depth;
  return d;
}

}  // namespace

py::object problem_graph(Problem& p) {
  if (const auto* pp = dynamic_cast<const PathProblem*>(&p)) return graph_dict(pp->graph());
  return py::none();
}

py::object problem_levels(Problem& p) {
  if (const auto* pp = dynamic_cast<const PathProblem*>(&p)) return to_array(pp->graph().levels_m());
  return py::none();
}

py::object problem_bounds(Problem& p) {
  const Instance& i = p.instance();
  if (dynamic_cast<const PathProblem*>(&p)) {
    // z0..zN: z0 is the fixed start depth, z1..zN within [UB, LB].
    const int n = i.stages();
    std::vector<double> lo(n + 1, i.auv.depth_min_m), hi(n + 1, i.auv.depth_max_m);
    lo[0] = hi[0] = i.auv.start_depth_m;
    return py::make_tuple(to_array(lo), to_array(hi));
  }
  if (const auto* pp = dynamic_cast<const ParamProblem*>(&p)) {
    std::vector<double> lo, hi;
    for (const auto& v : pp->variables()) lo.push_back(v.lower), hi.push_back(v.upper);
    return py::make_tuple(to_array(lo), to_array(hi));
  }
  return py::none();
}

py::list problem_variables(Problem& p) {
  py::list out;
  if (const auto* pp = dynamic_cast<const ParamProblem*>(&p))
    for (const auto& v : pp->variables()) {
      py::dict d;
      d["name"] = v.name;
      d["unit"] = v.unit;
      d["integer"] = v.integer;
      d["lower"] = v.lower;
      d["upper"] = v.upper;
      d["grid"] = to_array(v.grid);
      out.append(d);
    }
  return out;
}

py::object problem_default_point(Problem& p) {
  if (const auto* pp = dynamic_cast<const ParamProblem*>(&p)) return to_array(pp->default_point());
  return py::none();
}

std::vector<std::string> problem_spaces(Problem& p) {
  std::vector<std::string> v;
  for (auto s : p.spaces()) v.push_back(to_string(s));
  return v;
}

void raise_translated(std::exception_ptr p) {
  try {
    std::rethrow_exception(p);
  } catch (const py::error_already_set&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const InfeasibleSolution& e) {
    PyErr_SetString(g_infeasible, e.what());
  } catch (const InputError& e) {
    PyErr_SetString(g_input, e.what());
  } catch (const std::invalid_argument& e) {  // bad specs, refused plugins (PluginError)
    PyErr_SetString(g_input, e.what());
  } catch (const NotPositiveDefinite& e) {
    PyErr_SetString(
        g_numerical,
        (std::string("numerical failure (not caused by the input as validated; please report it): ") + e.what()).c_str());
  } catch (const NumericalError& e) {
    PyErr_SetString(g_numerical, e.what());
  } catch (const std::exception& e) {
    PyErr_SetString(g_error, (std::string("error: ") + e.what()).c_str());
  }
}

std::vector<double> vector_arg(const py::handle& x, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  if (!a || a.ndim() != 1) throw py::value_error(std::string(what) + ": expected a one-dimensional sequence of numbers");
  return std::vector<double>(a.data(), a.data() + a.size());
}

PyProblem::PyProblem(std::shared_ptr<const Instance> instance, const std::string& spec) : inst(std::move(instance)), spec(spec) {
  problem = make_applicable_problem(spec, *inst);
}

PathProblem* PyProblem::path() const { return dynamic_cast<PathProblem*>(problem.get()); }
ParamProblem* PyProblem::params() const { return dynamic_cast<ParamProblem*>(problem.get()); }

Solution solution_of(const Problem& problem, const py::handle& x) {
  Solution s;
  if (problem.has_space(DecisionSpace::Policy)) {
    if (!py::isinstance<py::str>(x)) throw py::type_error("adaptive_routing: expected the policy file's JSON text (a str)");
    s.policy_json = x.cast<std::string>();
  } else if (const ParamProblem* pp = dynamic_cast<const ParamProblem*>(&problem); pp && py::isinstance<py::dict>(x)) {
    const auto d = x.cast<py::dict>();
    std::string known;
    for (const auto& v : pp->variables()) known += (known.empty() ? "" : ", ") + v.name;
    for (const auto& [k, v] : d) {
      const std::string key = py::str(k);
      bool found = false;
      for (const auto& var : pp->variables()) found |= var.name == key;
      if (!found) throw InputError("(params)", key, "a parameter of " + problem.name() + " (" + known + ")");
    }
    for (const auto& var : pp->variables()) {
      if (!d.contains(var.name)) throw InputError("(params)", var.name, "a value (the parameters are " + known + ")");
      s.params.push_back(d[py::str(var.name)].cast<double>());
    }
  } else if (pp) {
    s.params = vector_arg(x, "params");
  } else {
    s.depths_m = vector_arg(x, "path");
  }
  return s;
}

Solution PyProblem::solution(const py::handle& x) const { return solution_of(*problem, x); }

std::vector<ObjectiveValue> PyProblem::evaluate(const Solution& s) {
  std::lock_guard<std::mutex> lock(mutex);
  std::vector<ObjectiveValue> v = problem->report(s);  // checks s; every figure finite
  problem->objective().count_evaluation();
  return v;
}

py::dict objectives_dict(const std::vector<ObjectiveValue>& v) {
  py::dict out;
  py::dict all;
  for (const auto& o : v) {
    py::dict e;
    e["value"] = o.value;
    e["unit"] = o.unit;
    all[py::str(o.name)] = e;
  }
  if (!v.empty()) {
    out["objective"] = v.front().name;
    out["value"] = v.front().value;
    out["unit"] = v.front().unit;
  }
  out["objectives"] = all;
  return out;
}

void bind_core(py::module_& m) {
  py::class_<Instance, std::shared_ptr<Instance>>(m, "Instance", "An instance file, loaded and validated (load_instance)")
      .def_property_readonly("name", [](const Instance& i) { return i.name; })
      .def_property_readonly("description", [](const Instance& i) { return i.description; })
      .def_property_readonly("file", [](const Instance& i) { return i.file; })
      .def_property_readonly("content_hash", [](const Instance& i) { return i.content_hash; })
      .def_property_readonly("stages", &Instance::stages)
      .def_property_readonly("has_acoustics", [](const Instance& i) { return i.has_acoustics; })
      .def_property_readonly("has_routing", [](const Instance& i) { return i.routing.has_value(); })
      .def_property_readonly("max_range_m", [](const Instance& i) { return i.section.max_range_m; })
      .def_property_readonly(
          "bathymetry", [](const Instance& i) { return curve_array(i.section.bathymetry_m); },
          "(n, 2) array of (range_m, seabed depth_m) points, piecewise linear")
      .def_property_readonly(
          "svp",
          [](const Instance& i) {
            py::dict d;
            d["range_m"] = to_array(i.svp.mean_m_s.r.x);
            d["depth_m"] = to_array(i.svp.mean_m_s.z.x);
            d["mean_m_s"] = field_array(i.svp.mean_m_s);
            d["sigma_range_m"] = to_array(i.svp.sigma_m_s.r.x);
            d["sigma_depth_m"] = to_array(i.svp.sigma_m_s.z.x);
            d["sigma_m_s"] = field_array(i.svp.sigma_m_s);
            d["Lr_m"] = i.svp.Lr_m;
            d["Lz_m"] = i.svp.Lz_m;
            d["noise_variance"] = i.svp.noise_variance;
            d["unresolved_variance"] = i.svp.unresolved_variance;
            return d;
          },
          "SVP prior: mean_m_s and sigma_m_s as (depths, ranges) arrays on their axes, Lr_m, Lz_m, "
          "noise_variance and unresolved_variance in (m/s)^2")
      .def_property_readonly("auv",
                             [](const Instance& i) {
                               py::dict d;
                               d["speed_m_s"] = i.auv.speed_m_s;
                               d["ctd_rate_hz"] = i.auv.ctd_rate_hz;
                               d["max_pitch_deg"] = i.auv.max_pitch_deg;
                               d["depth_min_m"] = i.auv.depth_min_m;
                               d["depth_max_m"] = i.auv.depth_max_m;
                               d["seabed_clearance_m"] = i.auv.seabed_clearance_m;
                               d["start_depth_m"] = i.auv.start_depth_m;
                               return d;
                             })
      .def_property_readonly(
          "graph",
          [](const Instance& i) {
            std::unique_ptr<PathGraph> g;
            {
              py::gil_scoped_release release;
              g = std::make_unique<PathGraph>(i);
            }
            return graph_dict(*g);
          },
          "the path graph: nodes, arcs ((n, 2) node ids), paths (exact int), stages, levels_m, stage_levels_m, ...")
      .def("__repr__", [](const Instance& i) { return "<areabench.Instance '" + i.name + "' (" + i.file + ")>"; });

  m.def(
      "load_instance",
      [](const std::string& path) {
        std::shared_ptr<Instance> i;
        {
          py::gil_scoped_release release;
          i = std::make_shared<Instance>(load_valid_instance(path));
        }
        return i;
      },
      py::arg("path"),
      "Parse and validate an instance file, with the verdict of `areabench validate` (InputError naming the file and field)");

  py::class_<PyProblem, std::shared_ptr<PyProblem>> problem(m, "_Problem");
  describe(problem, [](PyProblem& p) -> Problem& { return *p.problem; });
  problem
      .def(py::init([](std::shared_ptr<Instance> inst, const std::string& spec) {
             py::gil_scoped_release release;
             return std::make_shared<PyProblem>(std::move(inst), spec);
           }),
           py::arg("instance"), py::arg("spec"))
      .def_property_readonly("spec", [](const PyProblem& p) { return p.spec; })
      .def_property_readonly("instance", [](const PyProblem& p) { return std::const_pointer_cast<Instance>(p.inst); })
      .def_property_readonly("evaluations", [](const PyProblem& p) { return p.problem->objective().evaluations(); })
      .def(
          "check",
          [](PyProblem& p, const py::handle& x) {
            const Solution s = p.solution(x);
            py::gil_scoped_release release;
            p.problem->check(s);
          },
          py::arg("x"))
      .def(
          "evaluate",
          [](PyProblem& p, const py::handle& x) {
            const Solution s = p.solution(x);
            std::vector<ObjectiveValue> v;
            {
              py::gil_scoped_release release;
              v = p.evaluate(s);
            }
            return objectives_dict(v);
          },
          py::arg("x"))
      .def(
          "_solve",
          [](PyProblem& p, const std::string& solver_spec, double time_limit, long long max_evals, std::uint64_t seed,
             const py::object& init) {
            SolveOptions so;
            if (!(time_limit >= 0) || !std::isfinite(time_limit))
              throw InputError("(solve)", "time_limit", "a finite number of seconds >= 0 (0: no limit)");
            if (time_limit > 0) so.budget.time_limit_s = time_limit;
            if (max_evals == 0 || max_evals < -1)
              throw InputError("(solve)", "max_evals", "an evaluation budget >= 1, or -1 for none");
            so.budget.max_evaluations = max_evals;
            if (seed > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
              throw InputError("(solve)", "seed", "an integer in [0, 2^63-1]");
            so.seed = seed;
            if (!init.is_none()) so.initial = p.solution(init);
            std::string out, policy;
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(p.mutex);
              auto solver = make_solver(solver_spec);
              if (!so.initial.empty()) p.problem->check(so.initial);
              const RunOutcome run = run_solver(*p.problem, *solver, so);
              const json routing = runner::routing_json(*p.problem, run.summary, "");
              out = runner::solve_json(*p.problem, solver_spec, so.seed, run, routing).dump();
              if (!routing.is_null()) policy = run.summary.solution.policy_json;
            }
            return py::make_tuple(out, policy);
          },
          py::arg("solver"), py::arg("time_limit"), py::arg("max_evals"), py::arg("seed"), py::arg("init"));

  // bench/python/bench_evaluate.py: `repeats` calls of the C++ scoring call (Objective::evaluate,
  // what the built-in solvers call) on x, timed in C++ (seconds, steady clock), for the ratio
  // of the Python evaluate to it in the same process.
  m.def(
      "_time_cpp_evaluate",
      [](PyProblem& p, const py::handle& x, int repeats) {
        const Solution s = p.solution(x);
        py::gil_scoped_release release;
        std::lock_guard<std::mutex> lock(p.mutex);
        p.problem->check(s);
        double sink = 0;
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < repeats; ++i) sink += p.problem->objective().evaluate(s);
        const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!std::isfinite(sink)) throw NumericalError("timing loop: objective not finite");
        return dt;
      },
      py::arg("problem"), py::arg("x"), py::arg("repeats"));
  m.def(
      "version", [] { return std::string(kVersion); }, "areabench's version (project() in CMakeLists.txt)");
  m.def("build_commit", [] { return std::string(build_commit()); });
  m.def(
      "_list",
      [](const std::string& what) {
        std::vector<std::string> v;
        if (what == "solvers")
          for (const auto& s : solver_registry().all()) v.push_back(s.name);
        else if (what == "problems")
          for (const auto& s : problem_registry().all()) v.push_back(s.name);
        else if (what == "objectives")
          for (const auto& s : objective_registry().all()) v.push_back(s.name);
        else
          throw std::invalid_argument("list: expected solvers, problems or objectives, got '" + what + "'");
        return v;
      },
      py::arg("what"));
  m.def("plugin_search_path", &plugin_search_path, "the folders searched for plugins, in order");
}

}  // namespace areabench::python

PYBIND11_MODULE(_areabench, m) {
  using namespace areabench::python;
  m.doc() = "areabench: benchmark optimization solvers on AUV sampling problems (compiled part)";
  g_error = PyErr_NewException("areabench.Error", PyExc_RuntimeError, nullptr);
  py::tuple input_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
  g_input = PyErr_NewException("areabench.InputError", input_bases.ptr(), nullptr);
  g_infeasible = PyErr_NewException("areabench.InfeasibleError", g_input, nullptr);
  g_numerical = PyErr_NewException("areabench.NumericalError", g_error, nullptr);
  g_budget = PyErr_NewException("areabench.BudgetExhausted", g_error, nullptr);
  m.attr("Error") = py::handle(g_error);
  m.attr("InputError") = py::handle(g_input);
  m.attr("InfeasibleError") = py::handle(g_infeasible);
  m.attr("NumericalError") = py::handle(g_numerical);
  m.attr("BudgetExhausted") = py::handle(g_budget);
  py::register_exception_translator(&raise_translated);
  bind_core(m);
  bind_tasks(m);
  bind_routing(m);
}
