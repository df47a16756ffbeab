#include "areabench/runner/suite.hpp"

#include <cstdlib>
#include <glob.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <set>

#include "areabench/protocol.hpp"
#include "areabench/plugin.hpp"
#include "areabench/registry.hpp"
#include "areabench/runner/ask_tell.hpp"
#include "areabench/runner/generate.hpp"
#include "areabench/json_reader.hpp"

namespace areabench::runner {

using detail::JNode;
namespace fs = std::filesystem;

namespace {

template <class Info>
std::string canonical(const Registry<Info>& reg, const std::string& text) {
  Spec s = parse_spec(text);
  const Info& info = reg.get(s.name);
  Params check(info.name, info.params, s.values);  // throws on unknown keys / ill-typed values
  for (const auto& p : info.params) {
    auto it = s.values.find(p.name);
    if (it == s.values.end()) continue;
    // Numbers compare by value ("1e7" is the default 10000000); the check above validated them.
    const bool numeric = p.type == ParamType::Int || p.type == ParamType::Real;
    if (it->second == p.default_value ||
        (numeric && std::strtod(it->second.c_str(), nullptr) == std::strtod(p.default_value.c_str(), nullptr)))
      s.values.erase(it);
  }
  return s.str();
}

Budget read_budget(const JNode& n, Budget b, double* hard_limit) {
  n.only({"time_s", "evaluations", "hard_limit_s"});
  if (auto t = n.opt("time_s")) b.time_limit_s = t->positive();
  if (auto e = n.opt("evaluations")) {
    b.max_evaluations = e->integer();
    if (b.max_evaluations < 1 && b.max_evaluations != -1) e->fail("expected a positive integer, or -1 for unlimited");
  }
  if (auto h = n.opt("hard_limit_s")) *hard_limit = h->positive();
  return b;
}

// Default hard limit: twice the solver's own time budget plus 30 s for set-up and reporting.
double default_hard_limit(const Budget& b) {
  return std::isfinite(b.time_limit_s) ? 2 * b.time_limit_s + 30 : 0;
}

int read_repetitions(const JNode& n) {
  const long long r = n.integer();
  if (r < 1 || r > 100000) n.fail("expected an integer in [1, 100000]");
  return static_cast<int>(r);
}

// {"name", "command", "version", "cwd", "grace_s", "idle_timeout_s"} (instances/suites/README.md).
// A relative cwd is relative to the suite file's folder, which is also the default cwd.
ExternalSolver read_external(const JNode& n, const fs::path& dir) {
  n.only({"name", "command", "version", "cwd", "grace_s", "idle_timeout_s"});
  ExternalSolver x;
  x.name = n.at("name").string();
  x.version = n.string_or("version", "");
  JNode cmd = n.at("command");
  if (!cmd.is_array() || cmd.size() == 0) cmd.fail("expected a non-empty array of strings (argv; no shell)");
  for (size_t i = 0; i < cmd.size(); ++i) {
    x.command.push_back(cmd[i].string());
    if (x.command.back().empty() || x.command.back().find('\0') != std::string::npos)
      cmd[i].fail("expected a non-empty string without NUL characters");
  }
  const std::string cwd = n.string_or("cwd", ".");
  x.cwd = fs::path(cwd).is_absolute() ? cwd : (dir / cwd).lexically_normal().string();
  if (x.cwd.empty()) x.cwd = ".";
  std::error_code ec;
  if (!fs::is_directory(x.cwd, ec)) (n.has("cwd") ? n.at("cwd") : n).fail("expected an existing folder as the working directory, '" + x.cwd + "' is not one");
  if (auto g = n.opt("grace_s")) x.grace_s = g->in_range(0, 3600, "s");
  if (auto t = n.opt("idle_timeout_s")) x.idle_timeout_s = t->in_range(0, 1e6, "s", true);
  return x;
}

std::vector<std::string> glob_files(const std::string& pattern) {
  glob_t g{};
  std::vector<std::string> out;
  if (::glob(pattern.c_str(), 0, nullptr, &g) == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  return out;
}

}  // namespace

std::string canonical_solver_spec(const std::string& spec) { return canonical(solver_registry(), spec); }
std::string canonical_problem_spec(const std::string& spec) { return canonical(problem_registry(), spec); }

std::uint64_t run_seed(std::uint64_t suite_seed, const std::string& instance_hash, const std::string& solver_spec,
                       int repetition) {
  const std::string key = std::to_string(suite_seed) + "|" + instance_hash + "|" + solver_spec + "|" + std::to_string(repetition);
  return detail::fnv1a64(key) & 0x7fffffffffffffffull;
}

std::string run_key(const std::string& instance_hash, const std::string& problem, const std::string& solver_spec,
                    const Budget& budget, std::uint64_t suite_seed, int repetition) {
  const std::string b = fmt::format("t={:.17g},e={}", budget.time_limit_s, budget.max_evaluations);
  return instance_hash + "|" + problem + "|" + solver_spec + "|" + b + "|seed=" + std::to_string(suite_seed) +
         "|rep=" + std::to_string(repetition);
}

namespace {

// "plugins": solver plugin files (relative to the suite file), registered before the solvers
// are read so that "solvers" may name theirs (core/include/areabench/plugin.hpp).
void load_suite_plugins(const JNode& v, const fs::path& dir) {
  if (!v.is_array()) v.fail("expected an array of solver plugin files (areabench_add_solver_plugin libraries)");
  for (size_t i = 0; i < v.size(); ++i) {
    JNode e = v[i];
    if (!e.is_string()) e.fail("expected a solver plugin file name (relative to the suite file)");
    const std::string name = e.string();
    const std::string full = fs::path(name).is_absolute() ? name : (dir / name).lexically_normal().string();
    try {
      load_solver_plugin(full, solver_registry());
    } catch (const PluginError& x) {
      e.fail(std::string("a loadable solver plugin: ") + x.what());
    }
  }
}

// "instances": files, globs (JSON Schema files skipped) and generated families; the same
// content listed twice runs once.
void read_suite_instances(const JNode& list, const fs::path& dir, Suite& s) {
  if (list.size() == 0) list.fail("expected at least one instance");
  std::set<std::string> seen;
  auto add = [&](Instance inst, std::string source) {
    if (!seen.insert(inst.content_hash).second) return;  // same content listed twice
    s.instances.push_back({std::move(inst), std::move(source)});
  };
  for (size_t i = 0; i < list.size(); ++i) {
    JNode e = list[i];
    if (e.is_string()) {
      const std::string pat = e.string();
      const std::string full = fs::path(pat).is_absolute() ? pat : (dir / pat).lexically_normal().string();
      std::vector<std::string> files;
      if (pat.find_first_of("*?[") != std::string::npos) {
        // A glob skips JSON Schema files (instances/instance.schema.json sits beside the instances).
        for (auto& f : glob_files(full))
          if (f.size() < 12 || f.compare(f.size() - 12, 12, ".schema.json") != 0) files.push_back(f);
        if (files.empty()) e.fail("expected a glob matching at least one instance file (relative to the suite file), '" + full + "' matches none");
      } else {
        if (!fs::is_regular_file(full)) e.fail("expected an instance file (relative to the suite file); '" + full + "' does not exist");
        files.push_back(full);
      }
      for (const auto& f : files) add(load_valid_instance(f), f);
    } else if (e.is_object()) {
      e.only({"generate", "count", "seed"});
      const std::string fam = e.at("generate").string();
      bool known = false;
      for (const auto& f : generator_families()) known |= f == fam;
      if (!known) {
        std::string names;
        for (const auto& f : generator_families()) names += (names.empty() ? "" : ", ") + f;
        e.at("generate").fail("expected a generator family (" + names + "), got '" + fam + "'");
      }
      const long long count = e.at("count").integer();
      if (count < 1 || count > 10000) e.at("count").fail("expected an integer in [1, 10000]");
      long long gseed = 1;
      if (auto v = e.opt("seed")) {
        gseed = v->integer();
        if (gseed < 0) v->fail("expected a non-negative integer");
      }
      for (int k = 0; k < count; ++k) {
        const std::string label = "generate:" + fam + "/" + std::to_string(gseed) + "/" + std::to_string(k);
        Instance gen = parse_instance(generate_instance(fam, static_cast<std::uint64_t>(gseed), k), label);
        validate_instance(gen);
        add(std::move(gen), label);
      }
    } else {
      e.fail("expected an instance file, a glob, or {\"generate\": FAMILY, \"count\": N, \"seed\": S}");
    }
  }
}

// "problems": specs or "*" (every registered problem); default svp_path.
void read_suite_problems(std::optional<JNode> p, Suite& s) {
  if (!p) {
    s.problems.push_back("svp_path");
    return;
  }
  if (p->size() == 0) p->fail("expected at least one problem spec");
  for (size_t i = 0; i < p->size(); ++i) {
    JNode e = (*p)[i];
    const std::string spec = e.string();
    if (spec == "*") {
      for (const auto& info : problem_registry().all()) s.problems.push_back(info.name);
      continue;
    }
    try {
      s.problems.push_back(canonical_problem_spec(spec));
    } catch (const std::invalid_argument& ex) {
      e.fail(std::string("expected a registered problem spec: ") + ex.what());
    }
  }
}

// One entry of "solvers": "spec", "*" (every registered solver with default parameters), or
// {"spec": ..., "repetitions": n, "budget": {...}, "exclude": [names] (only with "*")}, or
// {"external": {...}, "repetitions": n, "budget": {...}} (a process over the ask-tell pipe).
// Wildcard expansions go to wild, the others to expl.
void read_suite_solver(JNode e, const fs::path& dir, int reps, const Budget& budget, double hard,
                       std::vector<SuiteSolver>& wild, std::vector<SuiteSolver>& expl) {
  SuiteSolver base;
  base.repetitions = reps;
  bool own_reps = false;  // the entry sets "repetitions": it applies even to a deterministic solver
  base.budget = budget;
  base.hard_limit_s = hard;
  std::string spec;
  std::set<std::string> exclude;
  if (e.is_string()) {
    spec = e.string();
  } else if (e.is_object()) {
    e.only({"spec", "external", "repetitions", "budget", "exclude"});
    if (auto x = e.opt("external")) {
      if (e.has("spec")) e.fail("expected either \"spec\" or \"external\", not both");
      base.external = read_external(*x, dir);
      try {
        spec = external_solver_spec(base.external.name, base.external.version);
      } catch (const std::invalid_argument& ex) {
        x->at("name").fail(ex.what());
      }
    } else {
      spec = e.at("spec").string();
    }
    if (auto r = e.opt("repetitions")) {
      base.repetitions = read_repetitions(*r);
      own_reps = true;
    }
    if (auto b = e.opt("budget")) {
      double h = -1;
      base.budget = read_budget(*b, budget, &h);
      base.hard_limit_s = h >= 0 ? h : default_hard_limit(base.budget);
    }
    if (auto x = e.opt("exclude")) {
      if (spec != "*") x->fail("expected 'exclude' only with \"spec\": \"*\"");
      for (size_t k = 0; k < x->size(); ++k) {
        const std::string name = (*x)[k].string();
        if (!solver_registry().find(name)) (*x)[k].fail("expected a registered solver name, got '" + name + "'");
        exclude.insert(name);
      }
    }
  } else {
    e.fail("expected a solver spec string (\"name:k=v\", or \"*\") or an object with \"spec\" or \"external\"");
  }
  if (spec == "*") {
    for (const auto& info : solver_registry().all()) {
      if (exclude.count(info.name)) continue;
      SuiteSolver w = base;
      w.spec = info.name;
      w.wildcard = true;
      if (!own_reps && !info.stochastic) w.repetitions = 1;
      wild.push_back(w);
    }
    return;
  }
  if (base.is_external()) {
    base.spec = spec;  // not registered: stochastic for the repetitions
    expl.push_back(base);
    return;
  }
  try {
    base.spec = canonical_solver_spec(spec);
  } catch (const std::invalid_argument& ex) {
    (e.is_object() ? e.at("spec") : e).fail(std::string("expected a registered solver spec: ") + ex.what());
  }
  if (!own_reps && deterministic_solver(base.spec)) base.repetitions = 1;
  expl.push_back(base);
}

void read_suite_solvers(const JNode& list, const fs::path& dir, int reps, const Budget& budget, double hard, Suite& s) {
  if (list.size() == 0) list.fail("expected at least one solver spec");
  std::vector<SuiteSolver> wild, expl;
  for (size_t i = 0; i < list.size(); ++i) read_suite_solver(list[i], dir, reps, budget, hard, wild, expl);
  // Explicit entries override wildcard entries with the same canonical spec; order: file order.
  std::set<std::string> explicit_specs;
  for (const auto& x : expl) explicit_specs.insert(x.spec);
  std::set<std::string> done;
  for (const auto& w : wild)
    if (!explicit_specs.count(w.spec) && done.insert(w.spec).second) s.solvers.push_back(w);
  for (const auto& x : expl)
    if (done.insert(x.spec).second) s.solvers.push_back(x);
}

}  // namespace

Suite parse_suite(const std::string& text, const std::string& file) {
  const detail::json doc = detail::parse_json_text(text, file);
  JNode root(doc, "", file);
  if (!root.is_object()) root.fail("expected a JSON object at the top level");
  root.only({"$schema", "name", "description", "seed", "repetitions", "budget", "instances", "problems", "solvers", "plugins"});
  Suite s;
  s.file = file;
  s.name = root.string_or("name", fs::path(file).stem().string());
  if (auto v = root.opt("seed")) {
    const long long x = v->integer();
    if (x < 0) v->fail("expected a non-negative integer");
    s.seed = static_cast<std::uint64_t>(x);
  }
  // Runs per stochastic solver when the suite does not say (issue 14: enough for the signed-rank
  // and Friedman statistics of compare; deterministic solvers run once regardless).
  int reps = kDefaultRepetitions;
  if (auto v = root.opt("repetitions")) reps = read_repetitions(*v);
  Budget budget;
  double hard = -1;
  if (auto b = root.opt("budget")) budget = read_budget(*b, budget, &hard);
  if (hard < 0) hard = default_hard_limit(budget);
  s.budget = budget;
  s.repetitions = reps;
  s.hard_limit_s = hard;
  const fs::path dir = fs::path(file).parent_path();

  if (auto v = root.opt("plugins")) load_suite_plugins(*v, dir);
  read_suite_instances(root.at("instances"), dir, s);
  read_suite_problems(root.opt("problems"), s);
  read_suite_solvers(root.at("solvers"), dir, reps, budget, hard, s);
  return s;
}

Suite load_suite(const std::string& path) { return parse_suite(detail::read_text_file(path, path), path); }

bool deterministic_solver(const std::string& spec) {
  const SolverInfo* info = solver_registry().find(spec.substr(0, spec.find(':')));
  return info && !info->stochastic;
}

std::vector<RunSpec> expand_runs(const Suite& s) {
  // A wildcard solver is left out of a problem whose decision spaces it does not take (a
  // yoyo_params or routing solver on a path problem would only answer unsupported).
  auto fits = [](const std::string& problem_spec, const SuiteSolver& sv) {
    if (!sv.wildcard) return true;
    const ProblemInfo* p = problem_registry().find(problem_spec.substr(0, problem_spec.find(':')));
    const SolverInfo* v = solver_registry().find(sv.spec.substr(0, sv.spec.find(':')));
    return !p || !v || solver_takes_problem(*v, *p);
  };
  std::vector<RunSpec> runs;
  for (int i = 0; i < static_cast<int>(s.instances.size()); ++i)
    for (const auto& p : s.problems)
      for (int k = 0; k < static_cast<int>(s.solvers.size()); ++k) {
        const SuiteSolver& sv = s.solvers[k];
        if (!fits(p, sv)) continue;
        for (int r = 0; r < sv.repetitions; ++r) {
          RunSpec x;
          x.instance = i;
          x.problem = p;
          x.solver = k;
          x.repetition = r;
          const std::string& h = s.instances[i].instance.content_hash;
          x.seed = run_seed(s.seed, h, sv.spec, r);
          x.key = run_key(h, p, sv.spec, sv.budget, s.seed, r);
          runs.push_back(std::move(x));
        }
      }
  return runs;
}

}  // namespace areabench::runner
