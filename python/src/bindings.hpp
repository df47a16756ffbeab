#pragma once
// Shared pieces of the Python module's translation units (module.cpp, tasks.cpp, routing_env.cpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>  // in every translation unit alike (pybind11: one set of type casters)

#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/objective.hpp"
#include "areabench/problem.hpp"
#include "areabench/solution.hpp"

namespace areabench::python {

namespace py = pybind11;

// The exception types (module.cpp): areabench.Error (RuntimeError), InputError (Error, ValueError:
// exit 2 on the CLI), InfeasibleError (InputError), NumericalError (Error: exit 1 on the CLI),
// BudgetExhausted (Error: an ask-tell task refused an evaluation).
extern PyObject* g_error;
extern PyObject* g_input;
extern PyObject* g_infeasible;
extern PyObject* g_numerical;
extern PyObject* g_budget;
// The C++ exception of std::current_exception() as one of them (py::register_exception_translator).
void raise_translated(std::exception_ptr p);

// areabench.Problem's compiled part: the instance it was built on, the problem, and a mutex that
// serialises evaluate / solve on it (they run without the GIL, possibly from several threads).
struct PyProblem {
  std::shared_ptr<const Instance> inst;
  std::string spec;
  std::unique_ptr<Problem> problem;
  std::mutex mutex;

  PyProblem(std::shared_ptr<const Instance> instance, const std::string& spec);
  PathProblem* path() const;
  ParamProblem* params() const;
  // The Python decision x as a Solution of this problem: a path z0..zN (sequence of metres), the
  // parameters (sequence in variable order, or a dict by name), or a policy's JSON text.
  Solution solution(const py::handle& x) const;
  // Problem::report (checks x, every figure finite) and one counted evaluation. Call without the GIL.
  std::vector<ObjectiveValue> evaluate(const Solution& s);
};

// A one-dimensional float sequence; py::value_error naming `what` otherwise.
std::vector<double> vector_arg(const py::handle& x, const char* what);
// {"objective": primary name, "value": v, "unit": u, "objectives": {name: {"value", "unit"}}}
py::dict objectives_dict(const std::vector<ObjectiveValue>& v);

// Python decision x -> Solution of `problem` (see PyProblem::solution).
Solution solution_of(const Problem& problem, const py::handle& x);

// What Problem and Task show of their problem (module.cpp).
py::object problem_graph(Problem& p);
py::object problem_levels(Problem& p);
py::object problem_bounds(Problem& p);
py::list problem_variables(Problem& p);
py::object problem_default_point(Problem& p);
std::vector<std::string> problem_spaces(Problem& p);

// The read-only description properties of a class wrapping a problem (get(T&) -> Problem&).
template <class T, class... Extra, class Get>
void describe(py::class_<T, Extra...>& c, Get get) {
  c.def_property_readonly("name", [get](T& t) { return get(t).name(); })
      .def_property_readonly("sense", [get](T& t) { return std::string(to_string(get(t).objective().sense())); })
      .def_property_readonly("objective", [get](T& t) { return get(t).objective().name(); })
      .def_property_readonly("unit", [get](T& t) { return get(t).objective().unit(); })
      .def_property_readonly("space", [get](T& t) { return std::string(to_string(get(t).spaces().front())); })
      .def_property_readonly("spaces", [get](T& t) { return problem_spaces(get(t)); })
      .def_property_readonly("graph", [get](T& t) { return problem_graph(get(t)); })
      .def_property_readonly("levels_m", [get](T& t) { return problem_levels(get(t)); })
      .def_property_readonly("bounds", [get](T& t) { return problem_bounds(get(t)); })
      .def_property_readonly("variables", [get](T& t) { return problem_variables(get(t)); })
      .def_property_readonly("default_point", [get](T& t) { return problem_default_point(get(t)); });
}

void bind_core(py::module_& m);
void bind_tasks(py::module_& m);    // Suite / Task (tasks.cpp)
void bind_routing(py::module_& m);  // RoutingEnv (routing_env.cpp)

}  // namespace areabench::python
