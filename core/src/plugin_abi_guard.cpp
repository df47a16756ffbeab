// Guards of the plugin ABI rule (core/include/areabench/plugin.hpp, "WHEN TO BUMP"): this file
// does not compile after a change that needs a new kPluginAbiMajor until the recorded layout
// digest is updated beside it. It includes plugin.hpp alone so that tests/plugins can compile it
// against an edited copy of the headers (plugins.abi_guard).
#include <type_traits>

#include "areabench/plugin.hpp"

namespace areabench {
namespace {

// The layout record against the digest recorded with the version. On a mismatch the compiler
// prints the new digest as the template argument of LayoutDigestIs<...>: a layout that crosses
// the plugin boundary changed; append {next major, that digest} to kPluginAbiHistory.
template <std::uint64_t Digest>
struct LayoutDigestIs {
  static_assert(Digest == std::end(kPluginAbiHistory)[-1].layout_digest,
                "the plugin ABI layout changed: bump kPluginAbiMajor by appending {next major, this template "
                "argument} to kPluginAbiHistory in core/include/areabench/plugin.hpp");
  static constexpr bool ok = true;
};
constexpr bool majors_increase() {
  for (std::size_t i = 1; i < std::size(kPluginAbiHistory); ++i)
    if (kPluginAbiHistory[i].major <= kPluginAbiHistory[i - 1].major) return false;
  return true;
}
static_assert(majors_increase(), "kPluginAbiHistory: each new layout needs the next major version (never reuse one)");
#if defined(__GLIBCXX__) && defined(__linux__) && (defined(__x86_64__) || defined(__aarch64__))
static_assert(LayoutDigestIs<plugin_layout_digest(plugin_layout())>::ok);
#endif

// The virtual functions a plugin calls or overrides, with their signatures: changing one (or
// adding a pure virtual, which makes the classes below abstract) fails here; bump the major.
static_assert(std::is_same_v<decltype(&Solver::name), std::string (Solver::*)() const>);
static_assert(std::is_same_v<decltype(&Solver::supports), bool (Solver::*)(const Problem&) const>);
static_assert(std::is_same_v<decltype(&Solver::solve), SolveSummary (Solver::*)(Problem&, const SolveOptions&)>);
static_assert(std::is_same_v<decltype(&Problem::name), std::string (Problem::*)() const>);
static_assert(std::is_same_v<decltype(&Problem::spaces), std::vector<DecisionSpace> (Problem::*)() const>);
static_assert(std::is_same_v<decltype(&Problem::instance), const Instance& (Problem::*)() const>);
static_assert(std::is_same_v<decltype(&Problem::objective), Objective& (Problem::*)()>);
static_assert(std::is_same_v<decltype(&Problem::check), void (Problem::*)(const Solution&) const>);
static_assert(std::is_same_v<decltype(&Problem::report), std::vector<ObjectiveValue> (Problem::*)(const Solution&)>);
static_assert(std::is_same_v<decltype(&PathProblem::graph), const PathGraph& (PathProblem::*)() const>);
static_assert(std::is_same_v<decltype(&ParamProblem::variables), const std::vector<ParamVariable>& (ParamProblem::*)() const>);
static_assert(std::is_same_v<decltype(&ParamProblem::default_point), std::vector<double> (ParamProblem::*)() const>);
static_assert(
    std::is_same_v<decltype(&ParamProblem::samples), std::vector<double> (ParamProblem::*)(const std::vector<double>&) const>);
static_assert(std::is_same_v<decltype(&Objective::name), std::string (Objective::*)() const>);
static_assert(std::is_same_v<decltype(&Objective::unit), std::string (Objective::*)() const>);
static_assert(std::is_same_v<decltype(&Objective::sense), Sense (Objective::*)() const>);
static_assert(std::is_same_v<decltype(&Objective::details), std::vector<ObjectiveValue> (Objective::*)(const Solution&) const>);
static_assert(std::is_same_v<decltype(&Objective::incremental), std::unique_ptr<IncrementalPathEvaluator> (Objective::*)()>);
static_assert(std::is_same_v<decltype(&IncrementalPathEvaluator::push),
                             double (IncrementalPathEvaluator::*)(double, double, double, double)>);
static_assert(std::is_same_v<decltype(Plugin::register_solvers), void (*)(std::vector<SolverInfo>&)>);
static_assert(std::is_same_v<decltype(SolverPluginEntry::make), std::unique_ptr<Solver> (*)(const void*)>);
struct KnownSolver final : Solver {
  std::string name() const override { return {}; }
  bool supports(const Problem&) const override { return false; }
  SolveSummary solve(Problem&, const SolveOptions&) override { return {}; }
};
static_assert(!std::is_abstract_v<KnownSolver>, "Solver gained a pure virtual function: bump kPluginAbiMajor");
struct KnownIncremental final : IncrementalPathEvaluator {
  double push(double, double, double, double) override { return 0; }
  void pop() override {}
  int depth() const override { return 0; }
  double value() const override { return 0; }
  void clear() override {}
};
static_assert(!std::is_abstract_v<KnownIncremental>, "IncrementalPathEvaluator gained a pure virtual: bump kPluginAbiMajor");
struct KnownPathProblem final : PathProblem {
  std::string name() const override { return {}; }
  const Instance& instance() const override { throw 0; }
  Objective& objective() override { throw 0; }
  void check(const Solution&) const override {}
  std::vector<ObjectiveValue> report(const Solution&) override { return {}; }
  const PathGraph& graph() const override { throw 0; }
};
static_assert(!std::is_abstract_v<KnownPathProblem>, "Problem or PathProblem gained a pure virtual: bump kPluginAbiMajor");
struct KnownObjective final : Objective {
  std::string name() const override { return {}; }
  std::string unit() const override { return {}; }
  std::vector<ObjectiveValue> details(const Solution&) const override { return {}; }
  double do_evaluate(const Solution&) override { return 0; }
};
static_assert(!std::is_abstract_v<KnownObjective>, "Objective gained a pure virtual: bump kPluginAbiMajor");
}  // namespace
}  // namespace areabench
