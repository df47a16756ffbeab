#include "common.hpp"

#include "areabench/distribute.hpp"
#include "areabench/errors.hpp"
#include "areabench/fileio.hpp"
#include "areabench/params.hpp"
#include "areabench/runner/mpi.hpp"

#include <cmath>
#include <limits>
#include <cstdio>
#include <iostream>
#include <iostream>
#include <sstream>
#include <streambuf>

#include <fmt/format.h>

namespace areabench::cli {

std::vector<double> parse_depths(const std::string& text, const std::string& option) {
  std::vector<double> z;
  if (text.empty()) throw Exit{kExitBadInput, option + ": expected comma-separated depths z0,z1,...,zN in metres"};
  size_t pos = 0;
  for (int i = 0;; ++i) {
    const size_t comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const auto v = parse_number(item);  // decimal only: no hex, no spaces, no inf/nan
    if (!v)
      throw Exit{kExitBadInput, option + ": waypoint " + std::to_string(i) + ": expected a depth in metres (a decimal number), got '" +
                                    item + "'" + (item.empty() ? " (empty: a stray comma?)" : "")};
    z.push_back(*v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return z;
}

double parse_seconds_option(const std::string& option, const std::string& text) {
  const auto v = parse_number(text);
  if (!v || *v < 0)
    throw Exit{kExitBadInput, option + " = '" + text + "': expected a finite number of seconds >= 0 (0: no limit)"};
  return *v;
}

long long parse_int_option(const std::string& option, const std::string& text, long long lo, long long hi,
                           const std::string& meaning) {
  const auto v = parse_integer(text);
  if (!v || *v < lo || *v > hi)
    throw Exit{kExitBadInput, option + " = '" + text + "': expected an integer in [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "]" + (meaning.empty() ? "" : " (" + meaning + ")")};
  return *v;
}

std::uint64_t parse_seed_option(const std::string& option, const std::string& text) {
  return static_cast<std::uint64_t>(
      parse_int_option(option, text, 0, std::numeric_limits<long long>::max(), "a random seed"));
}

std::string format_value(double v) {
  if (!std::isfinite(v)) throw NumericalError("a figure to print is " + fmt::format("{}", v) + ", not a result");
  return fmt::format("{:.6g}", v);
}

std::string totals_note(const std::vector<ObjectiveValue>& v) {
  for (const auto& o : v)
    if (o.name.size() > 17 && o.name.compare(o.name.size() - 17, 17, ".unresolved_total") == 0)
      return "note: posterior = prior_total - reduction + unresolved_total; unresolved_total is the part of the "
             "variance (Lambda_c2, Eq. 5.9) that no measurement removes\n";
  return "";
}


namespace {
// The JSON path of the first non-finite number ("" if none); explicit nulls are fine.
std::string non_finite_at(const json& j, const std::string& at) {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? "" : at;
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (std::string p = non_finite_at(it.value(), at + "." + it.key()); !p.empty()) return p;
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      if (std::string p = non_finite_at(j[i], at + "[" + std::to_string(i) + "]"); !p.empty()) return p;
  }
  return "";
}
}  // namespace

void require_finite_json(const json& j, const std::string& what) {
  if (const std::string at = non_finite_at(j, ""); !at.empty())
    throw NumericalError(what + ": the figure " + (at[0] == '.' ? at.substr(1) : at) + " is not finite");
}

void print_json(const json& j, bool guard) {
  if (guard) require_finite_json(j, "JSON output");
  std::cout << j.dump(2) << "\n";
}

void write_file_atomic(const std::string& path, const std::string& text, const std::string& option) {
  if (dist::rank() != 0) return;  // under McRanks rank 0 writes
  areabench::write_file_atomic(path, text, option);
}

namespace {
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c == EOF ? 0 : c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};
}  // namespace

struct McRanks::Impl {
  runner::mpi::World world;
  std::unique_ptr<runner::mpi::DistributionScope> scope;
  NullBuffer null;
  std::streambuf* cout_buf = nullptr;
};

McRanks::McRanks() : impl_(std::make_unique<Impl>()) {
  impl_->world = runner::mpi::start();
  if (!impl_->world.active) return;
  impl_->scope = std::make_unique<runner::mpi::DistributionScope>(impl_->world);
  dist::reset_counters();
  if (impl_->world.rank != 0) impl_->cout_buf = std::cout.rdbuf(&impl_->null);
}

McRanks::~McRanks() {
  if (!impl_->world.active) return;
  std::cout.flush();
  if (impl_->cout_buf) std::cout.rdbuf(impl_->cout_buf);
  const dist::Counters c = dist::counters();
  if (impl_->world.rank == 0 && impl_->world.size > 1)
    std::cerr << "areabench: " << c.loops << " Monte-Carlo loops over " << impl_->world.size << " ranks, rank 0 computed "
              << c.local_jobs << " of " << c.jobs << " jobs\n";
  impl_->scope.reset();
  runner::mpi::barrier();
  runner::mpi::stop();
}

CLI::App& export_group(CLI::App& app) {
  auto found = app.get_subcommands([](CLI::App* a) { return a->get_name() == "export"; });
  if (!found.empty()) return *found.front();
  auto* g = app.add_subcommand("export", "Write results in the formats other tools read (see `areabench export --help`)");
  g->require_subcommand(1);
  return *g;
}

void add_run_filter_options(CLI::App& c, runner::RunFilter& f) {
  c.add_option("--instance", f.instances, "only runs on this instance (name or content-hash prefix; repeatable)");
  c.add_option("--solver", f.solvers, "only this solver: a spec as stored (lookback:n=2) or a bare name (repeatable)");
  c.add_option("--problem", f.problems, "only this problem (svp_path, linear_tl_path, ...; repeatable)");
  c.add_option("--experiment", f.experiments, "only runs of this experiment id (experiments.id; repeatable)");
}

}  // namespace areabench::cli
