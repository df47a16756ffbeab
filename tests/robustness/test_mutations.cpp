// Mutation corpus over every field of bundled instances (issue 8): each numeric field set to 0,
// negative, huge, tiny, a NaN-like string, wrong types, null, or removed; each string field
// mangled. Each mutant is either refused with InputError (the CLI's exit 2) or accepted with a
// finite objective on a feasible path, within 2 s and 1 GB, in a forked child. Accepted mutants
// must also pass instances/instance.schema.json (the schema never stricter than the C++ checks).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "areabench/errors.hpp"
#include "areabench/graph.hpp"
#include "areabench/instance.hpp"
#include "areabench/oa/svp_variance.hpp"
#include "areabench/tl/setup.hpp"
#include "robust_helpers.hpp"

namespace areabench::robust {
namespace {

using json = nlohmann::json;

// Child verdicts (exit codes).
constexpr int kAccepted = 0, kRefused = 2, kNonFinite = 3, kOtherError = 4;

// Loads, builds the graph, walks one feasible path (first successor at every stage) and scores it
// with the shared SVP objective; sets up the PE when the instance has acoustics.
int check_in_child(const std::string& text, const std::string& label, std::string& msg) {
  try {
    const Instance inst = parse_instance(text, label);
    const PathGraph g(inst);
    // validate refuses an instance without a feasible path (InputError on field 'graph').
    const std::string no_path = label + ": field 'graph': expected at least one feasible path";
    if (g.stage_nodes(g.stages()).empty()) {
      msg = no_path;
      return kRefused;
    }
    // Nodes that reach the end (ids are in stage order), then the first such successor each stage.
    std::vector<char> reach(static_cast<size_t>(g.node_count()), 0);
    reach[static_cast<size_t>(g.end())] = 1;
    for (int u = g.end() - 1; u >= 0; --u)
      for (int s : g.successors(u)) reach[static_cast<size_t>(u)] |= reach[static_cast<size_t>(s)];
    if (!reach[0]) {
      msg = no_path;
      return kRefused;
    }
    std::vector<double> z;
    for (int node = 0; node != g.end();) {
      z.push_back(g.nodes()[static_cast<size_t>(node)].depth_m);
      int next = -1;
      for (int s : g.successors(node))
        if (reach[static_cast<size_t>(s)]) {
          next = s;
          break;
        }
      node = next;
    }
    const oa::SvpVarianceObjective obj(inst);
    Solution s;
    s.depths_m = z;
    for (const auto& v : obj.details(s))
      if (!std::isfinite(v.value)) {
        msg = v.name + " = " + std::to_string(v.value);
        return kNonFinite;
      }
    if (inst.has_acoustics) (void)tl::make_pe_setup(inst);
    return kAccepted;
  } catch (const InputError& e) {
    msg = e.what();
    return kRefused;
  } catch (const std::exception& e) {
    msg = e.what();
    return kOtherError;
  }
}

struct Verdict {
  int code = -1;
  double wall_s = 0, rss_mb = 0;
  std::string msg;
};

Verdict run_forked(const std::string& text, const std::string& label) {
  int p[2];
  if (pipe(p) != 0) return {};
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    close(p[0]);
    rlimit lim{};
    lim.rlim_cur = lim.rlim_max = 1024ull * 1024 * 1024;  // 1 GB: more is a failure, not a result
    setrlimit(RLIMIT_AS, &lim);
    std::string msg;
    const int code = check_in_child(text, label, msg);
    if (!msg.empty()) (void)!write(p[1], msg.data(), std::min<size_t>(msg.size(), 4000));
    _exit(code);
  }
  close(p[1]);
  Verdict v;
  int st = 0;
  rusage ru{};
  for (;;) {
    if (wait4(pid, &st, WNOHANG, &ru) == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > 10) {
      kill(pid, SIGKILL);
      wait4(pid, &st, 0, &ru);
      v.msg = "timed out after 10 s";
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  v.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  v.rss_mb = ru.ru_maxrss / 1024.0;
  char buf[4096];
  const ssize_t n = read(p[0], buf, sizeof buf);
  close(p[0]);
  if (n > 0) v.msg += std::string(buf, static_cast<size_t>(n));
  v.code = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
  return v;
}

struct Mutant {
  std::string label;
  json doc;
};

// Every leaf (and every member) of doc, replaced by each hostile value; members also removed.
void mutate(const json& root, const json& node, const json::json_pointer& at, std::vector<Mutant>& out) {
  auto put = [&](const std::string& what, const json& value) {
    json d = root;
    d[at] = value;
    out.push_back({at.to_string() + " = " + what, std::move(d)});
  };
  if (node.is_number()) {
    const double x = node.get<double>();
    for (double v : {0.0, -1.0, -x, 1e308, -1e308, 1e-300, x * 1e6, x * 1e-6, x + 0.5}) put(json(v).dump(), v);
    for (const char* s : {"NaN", "inf", "-Infinity", "1"}) put(std::string("\"") + s + "\"", s);
    put("null", nullptr);
    put("true", true);
    put("[]", json::array());
    put("{}", json::object());
  } else if (node.is_string()) {
    put("\"\"", "");
    put("\"a\\nb\"", "a\nsystem 'touch /tmp/areabench-pwned'");
    put("5", 5);
    put("null", nullptr);
  } else if (node.is_array()) {
    if (!at.empty()) {
      put("[]", json::array());
      put("null", nullptr);
      put("{}", json::object());
    }
    for (size_t i = 0; i < node.size(); ++i) mutate(root, node[i], at / i, out);
  } else if (node.is_object()) {
    if (!at.empty()) {
      put("null", nullptr);
      put("[]", json::array());
      put("7", 7);
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      json d = root;
      d[at].erase(it.key());
      out.push_back({(at / it.key()).to_string() + " removed", std::move(d)});
      mutate(root, it.value(), at / it.key(), out);
    }
  }
}

void corpus(const std::string& bundled) {
  const std::string src = read_file(source_path("instances/" + bundled));
  const json base = json::parse(src, nullptr, true, /*ignore_comments=*/true);
  std::vector<Mutant> muts;
  mutate(base, base, json::json_pointer(), muts);
  ASSERT_GT(muts.size(), 100u);
  const std::string dir = temp_dir("mut-" + bundled);
  std::ofstream verdicts(dir + "/verdicts.jsonl");
  int accepted = 0, refused = 0;
  double slowest = 0, biggest = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& m : muts) {
    const std::string label = source_path("instances/" + bundled);  // relative CSV paths keep working
    const Verdict v = run_forked(m.doc.dump(), label);
    slowest = std::max(slowest, v.wall_s);
    biggest = std::max(biggest, v.rss_mb);
    EXPECT_TRUE(v.code == kAccepted || v.code == kRefused) << bundled << " " << m.label << ": verdict " << v.code << " " << v.msg;
    EXPECT_LT(v.wall_s, 2.0) << bundled << " " << m.label;
    EXPECT_LT(v.rss_mb, 1024.0) << bundled << " " << m.label;
    if (v.code == kRefused) {
      ++refused;
      // The message names the file and a field (InputError's "FILE: field '...'").
      EXPECT_NE(v.msg.find("field '"), std::string::npos) << bundled << " " << m.label << ": " << v.msg;
    }
    if (v.code == kAccepted) ++accepted;
    verdicts << json{{"label", m.label}, {"doc", m.doc}, {"cpp", v.code == kAccepted ? "accepted" : "refused"}}.dump() << "\n";
  }
  verdicts.close();
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu mutants, %d accepted, %d refused; slowest %.3f s, peak %.0f MB, %.1f s in all\n", bundled.c_str(),
              muts.size(), accepted, refused, slowest, biggest, total);
  EXPECT_GT(refused, 0);
  EXPECT_GT(accepted, 0);  // e.g. x + 0.5 of a step or a description: plenty of mutants are fine
  if (access(AREABENCH_PYTHON, X_OK) != 0) GTEST_SKIP() << AREABENCH_PYTHON << " missing: schema agreement not checked";
  const CliRun r = [&] {
    CliRun out;
    char tmpl[] = "/tmp/areabench-schema-XXXXXX";
    const int fd = mkstemp(tmpl);
    const pid_t pid = fork();
    if (pid == 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      const std::string script = source_path("tests/robustness/schema_agreement.py");
      const std::string schema = source_path("instances/instance.schema.json");
      const std::string vf = dir + "/verdicts.jsonl";
      execl(AREABENCH_PYTHON, AREABENCH_PYTHON, script.c_str(), schema.c_str(), vf.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    out.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    close(fd);
    out.out = read_file(tmpl);
    unlink(tmpl);
    return out;
  }();
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(MutationCorpus, Mb06B5EveryField) { corpus("mb06-b5.json"); }
TEST(MutationCorpus, SmallEveryField) { corpus("small.json"); }

}  // namespace
}  // namespace areabench::robust
