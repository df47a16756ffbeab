#pragma once
// Shared pieces of the areabench subcommands.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "areabench/objective.hpp"
#include "areabench/solver.hpp"

namespace areabench::cli {

using json = nlohmann::json;

// Exit codes: 0 success, 1 internal failure, 2 bad input (file, field, path, spec, option).
constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2;

// Thrown by a subcommand to end with an exit code after printing `what()` to stderr.
struct Exit {
  int code;
  std::string message;
};

// Each subcommand registers itself with the app and sets the callback that runs it.
using CommandAdder = void (*)(CLI::App& app);

std::vector<double> parse_depths(const std::string& text);  // "z0,z1,..." metres; throws Exit{2}
json objectives_json(const std::vector<ObjectiveValue>& v);   // {"name": {"value": x, "unit": u}}
json summary_json(const SolveSummary& s);
std::string format_value(double v);  // 6 significant digits
// Writes text to path through a temporary and a rename (a reader sees the old or the new file,
// never half of one); failures throw Exit{2} naming `option` and the path.
void write_file_atomic(const std::string& path, const std::string& text, const std::string& option);
// Prints JSON to stdout with a trailing newline.
void print_json(const json& j);

}  // namespace areabench::cli
