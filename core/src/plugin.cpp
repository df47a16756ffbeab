// The plugin loader (areabench/plugin.hpp). Folders come from CMake (core/CMakeLists.txt):
// AREABENCH_PLUGIN_REL_DIR (from the install bindir to the install plugin folder),
// AREABENCH_BUILD_DIR / AREABENCH_BUILD_PLUGIN_DIR (this build tree) and
// AREABENCH_INSTALL_PLUGIN_DIR (the configured install prefix).
#include "areabench/plugin.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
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

// The file of the shared object that holds this code (dladdr), when it is not the executable:
// the Python module (python/), whose process's /proc/self/exe is the interpreter. Empty otherwise.
fs::path code_object() {
  Dl_info info{};
  if (!dladdr(reinterpret_cast<const void*>(&code_object), &info) || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path self = fs::canonical(info.dli_fname, ec);
  if (ec || self == fs::canonical("/proc/self/exe", ec)) return {};
  return self;
}

std::string fix(const std::string& plugin) {
  return "put the folder that holds " + file_name(plugin) +
         " of this areabench build first in AREABENCH_PLUGIN_DIR (folders separated by ':'), or rebuild"
         " (target areabench_plugin_" + plugin +
         ") or reinstall areabench (cmake --install puts the plugins in lib/areabench/plugins)";
}

[[noreturn]] void fail(const std::string& user, const std::string& why) {
  throw PluginError(user + " is not available: " + why);
}

// Opens the plugin file and checks the ABI; never unloaded (the solvers it makes and the
// functions it gives point into it).
const Plugin& open_plugin(const std::string& plugin, const std::string& user, const std::vector<std::string>& folders,
                          std::string& path) {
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
    fail(user, "its plugin " + file_name(plugin) + " was not found (searched " +
                   (searched.empty() ? std::string("no folder") : searched) + "); " + fix(plugin));
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = dlerror();
    fail(user, "the plugin " + path + " does not load (" + (e ? e : "unknown dlopen error") +
                   "); install the library it names, or " + fix(plugin));
  }
  using Entry = const Plugin* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(h, "areabench_plugin"));
  const Plugin* p = entry ? entry() : nullptr;
  if (!p) fail(user, path + " is not an areabench plugin (no areabench_plugin entry); " + fix(plugin));
  // Only the first member is read before the ABI matches (the rest may have another layout).
  if (p->abi != kPluginAbi)
    fail(user, "the plugin " + path + " was built for plugin ABI " + plugin_abi_text(p->abi) + ", this areabench " +
                   kVersion + " needs ABI " + plugin_abi_text(kPluginAbi) +
                   " (it comes from another build: other areabench headers or another compiler); " + fix(plugin));
  return *p;
}

struct Loaded {
  const Plugin* plugin;
  std::string path;
};
std::mutex g_mutex;
std::map<std::string, Loaded>& loaded() {
  static std::map<std::string, Loaded> m;
  return m;
}

const Loaded& load_cached(const std::string& plugin, const std::string& user) {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = loaded().find(plugin);
  if (it == loaded().end()) {
    std::string path;
    const Plugin& p = open_plugin(plugin, user, plugin_search_path(), path);
    it = loaded().emplace(plugin, Loaded{&p, path}).first;
  }
  return it->second;
}

const SolverPluginEntry& find_solver(const Loaded& l, const std::string& plugin, const std::string& solver,
                                     std::size_t options_size) {
  const Plugin& p = *l.plugin;
  const std::string user = "solver '" + solver + "'";
  std::string known;
  for (std::size_t i = 0; i < p.n_solvers; ++i) {
    const SolverPluginEntry& e = p.solvers[i];
    if (solver == e.solver) {
      if (e.options_size != options_size)
        fail(user, "the plugin " + l.path + " (areabench " + p.version + ") was built with another definition of the '" +
                       solver + "' options (" + std::to_string(e.options_size) + " bytes, this areabench " + kVersion +
                       ": " + std::to_string(options_size) + "); " + fix(plugin));
      return e;
    }
    known += (known.empty() ? "" : ", ") + std::string(e.solver);
  }
  fail(user, "the plugin " + l.path + " (" + p.dependency + ") does not provide it (it provides: " +
                 (known.empty() ? std::string("no solver") : known) + "); " + fix(plugin));
}

}  // namespace

std::string plugin_abi_text(std::uint64_t abi) { return fmt::format("0x{:016x}", abi); }

std::vector<std::string> plugin_search_path() {
  std::vector<std::string> dirs;
  auto add = [&](const fs::path& d) {
    const std::string s = d.lexically_normal().string();
    for (const auto& x : dirs)
      if (x == s) return;
    dirs.push_back(s);
  };
  // A ':'-separated list as PATH, searched in order; empty entries (a leading, trailing or
  // doubled ':') are skipped, not read as the current folder.
  if (const char* env = std::getenv("AREABENCH_PLUGIN_DIR")) {
    const std::string list = env;
    for (std::size_t start = 0; start <= list.size();) {
      const std::size_t end = std::min(list.find(':', start), list.size());
      if (end > start) add(list.substr(start, end - start));
      start = end + 1;
    }
  }
  std::error_code ec;
  // In the Python module the executable is the interpreter: its folders are those of the module.
  const fs::path so = code_object();
  const fs::path exe = so.empty() ? fs::canonical("/proc/self/exe", ec) : so;
  if (!ec) {
    add(exe.parent_path() / (so.empty() ? AREABENCH_PLUGIN_REL_DIR : AREABENCH_MODULE_PLUGIN_REL_DIR));
    const fs::path build = fs::weakly_canonical(AREABENCH_BUILD_DIR, ec);
    if (!ec && inside(exe, build)) add(AREABENCH_BUILD_PLUGIN_DIR);
  }
  add(AREABENCH_INSTALL_PLUGIN_DIR);
  return dirs;
}

const Plugin& load_plugin(const std::string& plugin, const std::string& user) {
  return *load_cached(plugin, user).plugin;
}

const Plugin& load_plugin(const std::string& plugin, const std::string& user, const std::vector<std::string>& folders) {
  std::string path;
  return open_plugin(plugin, user, folders, path);
}

const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver,
                                             std::size_t options_size, const std::vector<std::string>& folders) {
  Loaded l;
  l.plugin = &open_plugin(plugin, "solver '" + solver + "'", folders, l.path);
  return find_solver(l, plugin, solver, options_size);
}

const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver,
                                             std::size_t options_size) {
  return find_solver(load_cached(plugin, "solver '" + solver + "'"), plugin, solver, options_size);
}

void (*plugin_function_address(const std::string& plugin, const std::string& name, const char* type,
                               const std::string& user))() {
  const Loaded& l = load_cached(plugin, user);
  const Plugin& p = *l.plugin;
  for (std::size_t i = 0; i < p.n_functions; ++i) {
    const PluginFunction& f = p.functions[i];
    if (name != f.name) continue;
    if (std::strcmp(f.type, type) != 0)
      fail(user, "the plugin " + l.path + " (areabench " + p.version + ") was built with another type of " + name +
                     "; " + fix(plugin));
    return f.address;
  }
  fail(user, "the plugin " + l.path + " (" + p.dependency + ") has no function " + name + "; " + fix(plugin));
}

std::vector<std::string> loaded_plugins() {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::vector<std::string> v;
  for (const auto& [name, l] : loaded()) v.push_back(l.path);
  return v;
}

}  // namespace areabench
