#pragma once
// Shared helpers of the runner tests: temporary folders, running the CLI, small suite files.
#include <map>
#include <string>

#include "areabench/instance.hpp"
#include "areabench/runner/report.hpp"

namespace areabench::runner::test {

// A fresh empty folder under the system temp dir, removed at exit of the test program.
std::string temp_dir(const std::string& tag);
void write_file(const std::string& path, const std::string& text);
std::string read_file(const std::string& path);

struct CliResult {
  int code = -1;
  std::string output;  // stdout and stderr
};
// Runs the areabench CLI with the given arguments (shell-quoted by the caller where needed).
CliResult cli(const std::string& args);
std::string instance_path(const std::string& name);  // instances/<name>

// A real instance (load_runs parses every stored instance): fig7-10 under another name, with
// optional best_known entries (a JSON array); distinct names give distinct content hashes.
Instance named_instance(const std::string& name, const std::string& best_known_json = "");

// A ReportPlotter that keeps what a report section wrote, for its tests: files["data/NAME"] = the
// data file's content, figures[NAME] = the gnuplot commands (nothing is rendered).
struct RecordingPlotter : ReportPlotter {
  std::map<std::string, std::string> files, figures;
  std::string data(const std::string& name, const std::string& content) override {
    files["data/" + name] = content;
    return "data/" + name;
  }
  void render(const std::string& name, int, int, const std::string& body) override { figures[name] = body; }
};

}  // namespace areabench::runner::test
