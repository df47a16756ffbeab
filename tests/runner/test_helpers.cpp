#include "test_helpers.hpp"

#include <nlohmann/json.hpp>

#include "scratch.hpp"

namespace areabench::runner::test {

std::string temp_dir(const std::string& tag) { return areabench::test::scratch_dir("runner-test-" + tag); }
void write_file(const std::string& path, const std::string& text) { areabench::test::write_text(path, text); }
std::string read_file(const std::string& path) { return areabench::test::read_text(path); }

CliResult cli(const std::string& args) {
  const auto c = areabench::test::capture(std::string("'") + AREABENCH_CLI + "' " + args + " 2>&1");
  return {c.code, c.out};
}

std::string instance_path(const std::string& name) { return std::string(AREABENCH_SOURCE_DIR) + "/instances/" + name; }

Instance named_instance(const std::string& name, const std::string& best_known_json) {
  nlohmann::json j = nlohmann::json::parse(read_file(instance_path("fig7-10.json")), nullptr, true, true);
  j["name"] = name;
  if (!best_known_json.empty()) j["best_known"] = nlohmann::json::parse(best_known_json);
  return parse_instance(j.dump(), instance_path("fig7-10.json"));
}

}  // namespace areabench::runner::test
