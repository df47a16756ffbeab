#pragma once
// Shared pieces of the areabench subcommands.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <cstdint>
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

// "z0,z1,..." metres, decimal numbers only (no hex, no empty item, no trailing comma); throws
// Exit{2} naming the option and the waypoint.
std::vector<double> parse_depths(const std::string& text, const std::string& option = "--path");
// Strict option values; each throws Exit{2} "OPTION = 'text': expected ...".
double parse_seconds_option(const std::string& option, const std::string& text);  // finite, >= 0
long long parse_int_option(const std::string& option, const std::string& text, long long lo, long long hi,
                           const std::string& meaning = "");
std::uint64_t parse_seed_option(const std::string& option, const std::string& text);  // [0, 2^63-1]
json objectives_json(const std::vector<ObjectiveValue>& v);   // {"name": {"value": x, "unit": u}}
json summary_json(const SolveSummary& s);
std::string format_value(double v);  // 6 significant digits
// Prints JSON to stdout with a trailing newline.
void print_json(const json& j);

}  // namespace areabench::cli
