// Ask-tell benchmark tasks of a suite (areabench.Suite / areabench.Task): the library's
// AskTellTask (bench/runner/include/areabench/runner/ask_tell.hpp) counts the evaluations,
// enforces the budget, records the anytime curve, and ResultsRecorder writes the finished run
// into the results database exactly as `areabench run` does.
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include "areabench/errors.hpp"
#include "areabench/runner/ask_tell.hpp"
#include "areabench/runner/suite.hpp"
#include "bindings.hpp"

namespace areabench::python {

namespace {

using runner::AskTellTask;
using runner::EvalStatus;
using runner::Evaluation;
using runner::ResultsRecorder;
using runner::TaskSpec;

struct PySuite {
  std::shared_ptr<const runner::Suite> suite;
};

struct PyRecorder {
  std::shared_ptr<ResultsRecorder> rec;
  std::mutex mutex;
};

// One task of a suite for one solver; not thread-safe (AskTellTask), so calls are serialised.
struct PyTask {
  std::unique_ptr<AskTellTask> task;
  std::shared_ptr<PyRecorder> recorder;  // null: not recorded
  std::mutex mutex;
  Evaluation last;
  bool recorded = false;
};

py::dict budget_dict(const Budget& b) {
  py::dict d;
  d["max_evaluations"] = b.max_evaluations;
  d["time_limit_s"] = b.time_limit_s;
  return d;
}

py::dict evaluation_dict(const Evaluation& e) {
  py::dict d;
  d["status"] = to_string(e.status);
  if (e.status == EvalStatus::Ok)
    d["value"] = e.value;
  else
    d["value"] = py::none();
  d["message"] = e.message;
  d["improved"] = e.improved;
  d["evaluations"] = e.evaluations;
  d["evaluations_left"] = e.evaluations_left;
  d["elapsed_s"] = e.elapsed_s;
  d["time_left_s"] = e.time_left_s;
  d["budget_exhausted"] = e.budget_exhausted;
  if (!e.objectives.empty()) d["objectives"] = objectives_dict(e.objectives)["objectives"];
  return d;
}

}  // namespace

void bind_tasks(py::module_& m) {
  py::class_<TaskSpec, std::shared_ptr<TaskSpec>>(m, "_TaskSpec")
      .def_property_readonly("instance", [](const TaskSpec& t) { return std::const_pointer_cast<Instance>(t.instance); })
      .def_property_readonly("instance_source", [](const TaskSpec& t) { return t.instance_source; })
      .def_property_readonly("problem", [](const TaskSpec& t) { return t.problem; })
      .def_property_readonly("budget", [](const TaskSpec& t) { return budget_dict(t.budget); })
      .def_property_readonly("seed", [](const TaskSpec& t) { return t.seed; })
      .def_property_readonly("repetition", [](const TaskSpec& t) { return t.repetition; })
      .def_property_readonly("solver_spec", [](const TaskSpec& t) { return t.solver_spec; })
      .def_property_readonly("key", [](const TaskSpec& t) { return t.key; });

  py::class_<PySuite, std::shared_ptr<PySuite>>(m, "_Suite")
      .def(py::init([](const std::string& path) {
             py::gil_scoped_release release;
             auto s = std::make_shared<PySuite>();
             s->suite = std::make_shared<const runner::Suite>(runner::load_suite(path));
             return s;
           }),
           py::arg("path"))
      .def_property_readonly("name", [](const PySuite& s) { return s.suite->name; })
      .def_property_readonly("file", [](const PySuite& s) { return s.suite->file; })
      .def_property_readonly("seed", [](const PySuite& s) { return s.suite->seed; })
      .def_property_readonly("problems", [](const PySuite& s) { return s.suite->problems; })
      .def_property_readonly("instances",
                             [](const PySuite& s) {
                               std::vector<std::string> v;
                               for (const auto& i : s.suite->instances) v.push_back(i.instance.name);
                               return v;
                             })
      .def(
          "task_specs",
          [](const PySuite& s, const std::string& name, const std::string& version) {
            std::vector<TaskSpec> specs;
            {
              py::gil_scoped_release release;
              specs = runner::suite_tasks(s.suite, name, version);
            }
            std::vector<std::shared_ptr<TaskSpec>> out;
            for (auto& t : specs) out.push_back(std::make_shared<TaskSpec>(std::move(t)));
            return out;
          },
          py::arg("solver"), py::arg("version"))
      .def(
          "recorder",
          [](const PySuite& s, const std::string& db) {
            py::gil_scoped_release release;
            auto r = std::make_shared<PyRecorder>();
            r->rec = std::make_shared<ResultsRecorder>(db, s.suite);
            return r;
          },
          py::arg("db"));

  py::class_<PyRecorder, std::shared_ptr<PyRecorder>>(m, "_Recorder")
      .def_property_readonly("path", [](PyRecorder& r) { return r.rec->path(); })
      .def(
          "recorded",
          [](PyRecorder& r, const std::string& key) {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(r.mutex);
            return r.rec->recorded(key);
          },
          py::arg("key"));

  py::class_<PyTask, std::shared_ptr<PyTask>> task(m, "_Task");
  describe(task, [](PyTask& t) -> Problem& { return t.task->problem(); });
  task.def(py::init([](const std::shared_ptr<TaskSpec>& spec, const std::string& name, const std::string& version,
                       std::shared_ptr<PyRecorder> recorder) {
             auto t = std::make_shared<PyTask>();
             t->recorder = std::move(recorder);
             py::gil_scoped_release release;
             t->task = std::make_unique<AskTellTask>(*spec, name, version);
             return t;
           }),
           py::arg("spec"), py::arg("solver"), py::arg("version"), py::arg("recorder"))
      .def_property_readonly("instance", [](PyTask& t) { return std::const_pointer_cast<Instance>(t.task->spec().instance); })
      .def_property_readonly("problem", [](PyTask& t) { return t.task->spec().problem; })
      .def_property_readonly("budget", [](PyTask& t) { return budget_dict(t.task->spec().budget); })
      .def_property_readonly("seed", [](PyTask& t) { return t.task->spec().seed; })
      .def_property_readonly("repetition", [](PyTask& t) { return t.task->spec().repetition; })
      .def_property_readonly("key", [](PyTask& t) { return t.task->spec().key; })
      .def_property_readonly("solver", [](PyTask& t) { return t.task->spec().solver_spec; })
      .def_property_readonly("budget_exhausted", [](PyTask& t) { return t.task->budget_exhausted(); })
      .def_property_readonly("evaluations", [](PyTask& t) { return t.task->evaluations(); })
      .def_property_readonly("evaluations_left", [](PyTask& t) { return t.task->evaluations_left(); })
      .def_property_readonly("elapsed_s", [](PyTask& t) { return t.task->elapsed_s(); })
      .def_property_readonly("time_left_s", [](PyTask& t) { return t.task->time_left_s(); })
      .def_property_readonly("finished", [](PyTask& t) { return t.task->finished(); })
      .def_property_readonly("best_value",
                             [](PyTask& t) -> py::object {
                               if (!t.task->has_best()) return py::none();
                               return py::float_(t.task->best_value());
                             })
      .def_property_readonly("last", [](PyTask& t) { return evaluation_dict(t.last); })
      .def(
          "evaluate",
          [](PyTask& t, const py::handle& x, bool objectives) -> py::object {
            const Solution s = solution_of(t.task->problem(), x);
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(t.mutex);
              if (t.task->finished()) throw std::logic_error("task.evaluate: the task is finished");
              t.last = t.task->evaluate(s, objectives);
            }
            const Evaluation& e = t.last;
            switch (e.status) {
              case EvalStatus::Ok:
                if (objectives) return evaluation_dict(e);
                return py::float_(e.value);
              case EvalStatus::Infeasible:
                PyErr_SetString(g_infeasible, e.message.c_str());
                break;
              case EvalStatus::OverBudget:
                PyErr_SetString(g_budget, e.message.c_str());
                break;
              case EvalStatus::Error:
                PyErr_SetString(g_numerical, e.message.c_str());
                break;
            }
            throw py::error_already_set();
          },
          py::arg("x"), py::arg("objectives") = false)
      .def(
          "finish",
          [](PyTask& t, const py::object& x) {
            std::optional<Solution> final;
            if (!x.is_none()) final = solution_of(t.task->problem(), x);
            std::string summary;
            bool recorded = false;
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(t.mutex);
              const bool first = !t.task->finished();
              t.task->finish(final);
              if (first && t.recorder) {
                std::lock_guard<std::mutex> db(t.recorder->mutex);
                t.recorded = t.recorder->rec->record(*t.task);
              }
              recorded = t.recorded;
              summary = t.task->summary_json();
            }
            return py::make_tuple(summary, recorded);
          },
          py::arg("x") = py::none());
}

}  // namespace areabench::python
