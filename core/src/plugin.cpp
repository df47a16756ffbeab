// The solver-plugin loader (areabench/plugin.hpp). Folders come from CMake (core/CMakeLists.txt):
// AREABENCH_PLUGIN_REL_DIR (from the install bindir to the install plugin folder),
// AREABENCH_BUILD_DIR / AREABENCH_BUILD_PLUGIN_DIR (this build tree) and
// AREABENCH_INSTALL_PLUGIN_DIR (the configured install prefix).
#include "areabench/plugin.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "areabench/version.hpp"

namespace areabench {
namespace {

namespace fs = std::filesystem;

std::string file_name(const std::string& plugin) { return "areabench_plugin_" + plugin + ".so"; }

bool inside(const fs::path& file, const fs::path& dir) {
  const fs::path rel = file.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

std::string fix(const std::string& plugin) {
  return "set AREABENCH_PLUGIN_DIR to the folder that holds " + file_name(plugin) +
         " of this areabench build, or rebuild (target areabench_plugin_" + plugin +
         ") or reinstall areabench (cmake --install puts the plugins in lib/areabench/plugins)";
}

[[noreturn]] void fail(const std::string& solver, const std::string& why) {
  throw PluginError("solver '" + solver + "' is not available: " + why);
}

// Opens the plugin file, checks the ABI and returns its table; never unloaded (the solvers it
// makes point into it).
const SolverPlugin& open_plugin(const std::string& plugin, const std::string& solver,
                                const std::vector<std::string>& folders, std::string& path) {
  std::string searched;
  for (const auto& dir : folders) {
    const fs::path f = fs::path(dir) / file_name(plugin);
    searched += (searched.empty() ? "" : ", ") + f.string();
    std::error_code ec;
    if (fs::is_regular_file(f, ec)) {
      path = f.string();
      break;
    }
  }
  if (path.empty())
    fail(solver, "its plugin " + file_name(plugin) + " was not found (searched " +
                     (searched.empty() ? std::string("no folder") : searched) + "); " + fix(plugin));
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = dlerror();
    fail(solver, "the plugin " + path + " does not load (" + (e ? e : "unknown dlopen error") +
                     "); install the library it names, or " + fix(plugin));
  }
  using Entry = const SolverPlugin* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(h, "areabench_solver_plugin"));
  const SolverPlugin* p = entry ? entry() : nullptr;
  if (!p) fail(solver, path + " is not an areabench solver plugin (no areabench_solver_plugin entry); " + fix(plugin));
  // Only the first member is read before the ABI matches (the rest may have another layout).
  if (p->abi != kPluginAbi)
    fail(solver, "the plugin " + path + " was built for plugin ABI " + std::to_string(p->abi) +
                     ", this areabench " + kVersion + " needs ABI " +
                     std::to_string(kPluginAbi) + "; " + fix(plugin));
  return *p;
}

const SolverPluginEntry& find_entry(const SolverPlugin& p, const std::string& path, const std::string& plugin,
                                    const std::string& solver, std::size_t options_size) {
  std::string known;
  for (std::size_t i = 0; i < p.n_solvers; ++i) {
    const SolverPluginEntry& e = p.solvers[i];
    if (solver == e.solver) {
      if (e.options_size != options_size)
        fail(solver, "the plugin " + path + " (areabench " + p.version + ") was built with another definition of the '" +
                         solver + "' options (" + std::to_string(e.options_size) + " bytes, this areabench " +
                         kVersion + ": " + std::to_string(options_size) + "); " + fix(plugin));
      return e;
    }
    known += (known.empty() ? "" : ", ") + std::string(e.solver);
  }
  fail(solver, "the plugin " + path + " (" + p.dependency + ") does not provide it (it provides: " + known + "); " +
                   fix(plugin));
}

struct Loaded {
  const SolverPlugin* plugin;
  std::string path;
};
std::mutex g_mutex;
std::map<std::string, Loaded>& loaded() {
  static std::map<std::string, Loaded> m;
  return m;
}

}  // namespace

std::vector<std::string> plugin_search_path() {
  std::vector<std::string> dirs;
  auto add = [&](const fs::path& d) {
    const std::string s = d.lexically_normal().string();
    for (const auto& x : dirs)
      if (x == s) return;
    dirs.push_back(s);
  };
  if (const char* env = std::getenv("AREABENCH_PLUGIN_DIR"); env && *env) add(env);
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) {
    add(exe.parent_path() / AREABENCH_PLUGIN_REL_DIR);
    const fs::path build = fs::weakly_canonical(AREABENCH_BUILD_DIR, ec);
    if (!ec && inside(exe, build)) add(AREABENCH_BUILD_PLUGIN_DIR);
  }
  add(AREABENCH_INSTALL_PLUGIN_DIR);
  return dirs;
}

const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver,
                                             std::size_t options_size, const std::vector<std::string>& folders) {
  std::string path;
  const SolverPlugin& p = open_plugin(plugin, solver, folders, path);
  return find_entry(p, path, plugin, solver, options_size);
}

const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver,
                                             std::size_t options_size) {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = loaded().find(plugin);
  if (it == loaded().end()) {
    std::string path;
    const SolverPlugin& p = open_plugin(plugin, solver, plugin_search_path(), path);
    it = loaded().emplace(plugin, Loaded{&p, path}).first;
  }
  return find_entry(*it->second.plugin, it->second.path, plugin, solver, options_size);
}

std::vector<std::string> loaded_plugins() {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::vector<std::string> v;
  for (const auto& [name, l] : loaded()) v.push_back(l.path);
  return v;
}

}  // namespace areabench
