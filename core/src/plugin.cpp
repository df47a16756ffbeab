// The plugin loader (areabench/plugin.hpp). Folders come from CMake (core/CMakeLists.txt):
// AREABENCH_PLUGIN_REL_DIR (from the install bindir to the install plugin folder),
// AREABENCH_BUILD_DIR / AREABENCH_BUILD_PLUGIN_DIR (this build tree) and
// AREABENCH_INSTALL_PLUGIN_DIR (the configured install prefix).
#include "areabench/plugin.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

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
  fs::path self = fs::canonical(info.dli_fname, ec);
  if (ec || self == fs::canonical("/proc/self/exe", ec)) return {};
  return self;
}

std::string fix(const std::string& plugin) {
  return "put the folder that holds " + file_name(plugin) +
         " of this areabench build first in AREABENCH_PLUGIN_DIR (folders separated by ':'), or rebuild"
         " (target areabench_plugin_" +
         plugin + ") or reinstall areabench (cmake --install puts the plugins in lib/areabench/plugins)";
}

[[noreturn]] void fail(const std::string& user, const std::string& why) { throw PluginError(user + " is not available: " + why); }

// The stamp's verdict: "" when the plugin's ABI is this build's, else why not.
std::string abi_mismatch(const PluginAbiStamp& theirs) {
  const std::string ours = plugin_abi_text(kPluginAbiMajor, kPluginAbiMinor);
  if (theirs.magic != kPluginMagic)
    return "it has no versioned plugin ABI stamp (a plugin of areabench 0.1 before ABI 2, or not an areabench "
           "plugin); this areabench " +
           std::string(kVersion) + " has plugin ABI " + ours;
  if (theirs.major != kPluginAbiMajor)
    return "it was built for plugin ABI " + plugin_abi_text(theirs.major, theirs.minor) + ", this areabench " + kVersion +
           " has plugin ABI " + ours + " (another major version: the types it shares with areabench changed)";
  if (theirs.minor > kPluginAbiMinor)
    return "it was built for plugin ABI " + plugin_abi_text(theirs.major, theirs.minor) + ", newer than this areabench " +
           kVersion + "'s plugin ABI " + ours + " (upgrade areabench, or rebuild the plugin against this one)";
  if (theirs.n_layout != kPluginLayoutFields)
    return "it was built for plugin ABI " + plugin_abi_text(theirs.major, theirs.minor) + " with " +
           std::to_string(theirs.n_layout) + " layout figures, this areabench " + kVersion + " (plugin ABI " + ours + ") has " +
           std::to_string(kPluginLayoutFields);
  for (std::size_t i = 0; i < kPluginLayoutFields; ++i)
    if (theirs.layout[i] != kPluginAbi.layout[i])
      return "it was built for plugin ABI " + plugin_abi_text(theirs.major, theirs.minor) +
             " but with another layout: " + kPluginLayoutNames[i] + " is " + std::to_string(theirs.layout[i]) +
             " in the plugin and " + std::to_string(kPluginAbi.layout[i]) + " in this areabench " + kVersion + " (plugin ABI " +
             ours + "; another compiler or standard library, or headers changed without a version bump)";
  return {};
}

// dlopen()s a checked file and returns its table after the ABI check; never unloaded (the
// solvers it makes and the functions it gives point into it). `fix` ends the messages.
const Plugin& open_file(const std::string& path, const std::string& user, const std::string& fix_text) {
  check_plugin_file(path, user);
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = dlerror();
    fail(user, "the plugin " + path + " does not load (" + (e ? e : "unknown dlopen error") +
                   "); install the library it names, or " + fix_text);
  }
  using Entry = const Plugin* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(h, "areabench_plugin"));
  const Plugin* p = entry ? entry() : nullptr;
  if (!p) fail(user, path + " is not an areabench plugin (no areabench_plugin entry); " + fix_text);
  // Only the stamp is read before it matches (the rest may have another layout). Its first four
  // members exist in every table since ABI 2, and an older table (a 64-bit fingerprint first)
  // is at least that long.
  const std::string why = abi_mismatch(p->abi);
  if (!why.empty()) fail(user, "the plugin " + path + " is refused: " + why + "; " + fix_text);
  return *p;
}

// Finds areabench_plugin_<plugin>.so in `folders` and opens it.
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
  return open_file(path, user, fix(plugin));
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
// Canonical paths of the solver plugins loaded so far (dlopen() keeps one copy of each).
std::set<std::string>& solver_plugins() {
  static std::set<std::string> s;
  return s;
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
        fail(user, "the plugin " + l.path + " (areabench " + p.version + ") was built with another definition of the '" + solver +
                       "' options (" + std::to_string(e.options_size) + " bytes, this areabench " + kVersion + ": " +
                       std::to_string(options_size) + "); " + fix(plugin));
      return e;
    }
    known += (known.empty() ? "" : ", ") + std::string(e.solver);
  }
  fail(user, "the plugin " + l.path + " (" + p.dependency + ") does not provide it (it provides: " +
                 (known.empty() ? std::string("no solver") : known) + "); " + fix(plugin));
}

}  // namespace

std::string plugin_abi_text(std::uint32_t major, std::uint32_t minor) {
  return std::to_string(major) + "." + std::to_string(minor);
}

void check_plugin_file(const std::string& path, const std::string& user) {
  auto refuse = [&](const std::string& why) {
    fail(user, "the plugin " + path + " is not a complete shared library of this machine: " + why +
                   " (a truncated or half-written copy? install plugins by copying to a temporary name and renaming)");
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) refuse(std::string("cannot open it (") + std::strerror(errno) + ")");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) refuse(std::string("cannot stat it (") + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode)) refuse("it is not a regular file");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  // Reads exactly n bytes at off, or refuses.
  auto read_at = [&](void* buf, std::size_t n, std::uint64_t off, const char* what) {
    std::size_t got = 0;
    while (got < n) {
      const ssize_t r = ::pread(fd, static_cast<char*>(buf) + got, n - got, static_cast<off_t>(off + got));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) refuse(std::string("its ") + what + " cannot be read (the file ends at byte " + std::to_string(size) + ")");
      got += static_cast<std::size_t>(r);
    }
  };
  Elf64_Ehdr eh{};
  if (size < sizeof eh) refuse(std::to_string(size) + " bytes, shorter than an ELF header (" + std::to_string(sizeof eh) + ")");
  read_at(&eh, sizeof eh, 0, "ELF header");
  if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0) refuse("no ELF signature (not a shared library)");
  if (eh.e_ident[EI_CLASS] != ELFCLASS64) refuse("not a 64-bit ELF file");
#if defined(__x86_64__)
  constexpr unsigned machine = EM_X86_64;
#elif defined(__aarch64__)
  constexpr unsigned machine = EM_AARCH64;
#else
  const unsigned machine = eh.e_machine;
#endif
  if (eh.e_machine != machine) refuse("built for another machine (ELF e_machine " + std::to_string(eh.e_machine) + ")");
  if (eh.e_type != ET_DYN) refuse("not a shared object (ELF e_type " + std::to_string(eh.e_type) + ")");
  auto within = [&](std::uint64_t off, std::uint64_t len, const std::string& what) {
    if (off > size || len > size - off)
      refuse(what + " spans bytes " + std::to_string(off) + " to " + std::to_string(off + len) + " but the file has " +
             std::to_string(size));
  };
  if (eh.e_phnum == 0) refuse("no program headers");
  if (eh.e_phentsize != sizeof(Elf64_Phdr)) refuse("program header size " + std::to_string(eh.e_phentsize));
  within(eh.e_phoff, std::uint64_t{eh.e_phnum} * eh.e_phentsize, "the program header table");
  std::vector<Elf64_Phdr> ph(eh.e_phnum);
  read_at(ph.data(), ph.size() * sizeof(Elf64_Phdr), eh.e_phoff, "program header table");
  for (std::size_t i = 0; i < ph.size(); ++i)
    if (ph[i].p_type == PT_LOAD || ph[i].p_type == PT_DYNAMIC || ph[i].p_type == PT_INTERP || ph[i].p_type == PT_NOTE)
      within(ph[i].p_offset, ph[i].p_filesz, "segment " + std::to_string(i));
  if (eh.e_shnum != 0) {
    if (eh.e_shentsize != sizeof(Elf64_Shdr)) refuse("section header size " + std::to_string(eh.e_shentsize));
    within(eh.e_shoff, std::uint64_t{eh.e_shnum} * eh.e_shentsize, "the section header table");
    std::vector<Elf64_Shdr> sh(eh.e_shnum);
    read_at(sh.data(), sh.size() * sizeof(Elf64_Shdr), eh.e_shoff, "section header table");
    for (std::size_t i = 0; i < sh.size(); ++i)
      if (sh[i].sh_type != SHT_NOBITS && sh[i].sh_type != SHT_NULL)
        within(sh[i].sh_offset, sh[i].sh_size, "section " + std::to_string(i));
  }
}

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

const Plugin& load_plugin(const std::string& plugin, const std::string& user) { return *load_cached(plugin, user).plugin; }

const Plugin& load_plugin(const std::string& plugin, const std::string& user, const std::vector<std::string>& folders) {
  std::string path;
  return open_plugin(plugin, user, folders, path);
}

const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver, std::size_t options_size,
                                             const std::vector<std::string>& folders) {
  Loaded l;
  l.plugin = &open_plugin(plugin, "solver '" + solver + "'", folders, l.path);
  return find_solver(l, plugin, solver, options_size);
}

const SolverPluginEntry& solver_plugin_entry(const std::string& plugin, const std::string& solver, std::size_t options_size) {
  return find_solver(load_cached(plugin, "solver '" + solver + "'"), plugin, solver, options_size);
}

void (*plugin_function_address(const std::string& plugin, const std::string& name, const char* type, const std::string& user))() {
  const Loaded& l = load_cached(plugin, user);
  const Plugin& p = *l.plugin;
  for (std::size_t i = 0; i < p.n_functions; ++i) {
    const PluginFunction& f = p.functions[i];
    if (name != f.name) continue;
    if (std::strcmp(f.type, type) != 0)
      fail(user,
           "the plugin " + l.path + " (areabench " + p.version + ") was built with another type of " + name + "; " + fix(plugin));
    return f.address;
  }
  fail(user, "the plugin " + l.path + " (" + p.dependency + ") has no function " + name + "; " + fix(plugin));
}

bool is_solver_plugin_file_name(const std::string& name) {
  const std::string head = "areabench_solver_", tail = ".so";
  return name.size() > head.size() + tail.size() && name.compare(0, head.size(), head) == 0 &&
         name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
}

void load_solver_plugin(const std::string& file, Registry<SolverInfo>& registry) {
  const std::string user = "the solver plugin " + file;
  const std::string fix_text =
      "build it with areabench_add_solver_plugin() against this areabench (find_package(areabench), "
      "solvers/README.md)";
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(user, "the file does not exist (--plugin, a suite's \"plugins\" or AREABENCH_PLUGIN_DIR)");
  const std::string path = fs::canonical(file, ec).string();
  if (ec) fail(user, "cannot resolve its path (" + ec.message() + ")");
  for (const auto& info : registry.all())
    if (info.plugin == path) return;  // already registered here (--plugin and AREABENCH_PLUGIN_DIR)
  std::lock_guard<std::mutex> lock(g_mutex);
  const Plugin& p = open_file(path, user, fix_text);
  if (!p.register_solvers)
    fail(user, path +
                   " registers no solver (it is an internal areabench plugin, loaded by name when needed, or "
                   "a plugin without register_solvers); " +
                   fix_text);
  std::vector<SolverInfo> infos;
  p.register_solvers(infos);
  if (infos.empty()) fail(user, path + " registered no solver; " + fix_text);
  std::set<std::string> names;
  for (const auto& info : infos) {
    if (info.name.empty() || !info.make)
      fail(user, path + " registered a solver without " + (info.name.empty() ? "a name" : "a factory ('" + info.name + "')"));
    if (!names.insert(info.name).second) fail(user, path + " registers the solver '" + info.name + "' twice");
    if (const SolverInfo* old = registry.find(info.name))
      fail(user, path + " registers the solver '" + info.name + "', a name " +
                     (old->plugin.empty() ? std::string("of a built-in solver") : "already registered by " + old->plugin) +
                     "; rename the plugin's solver");
  }
  for (auto& info : infos) {
    info.plugin = path;
    registry.add(std::move(info));
  }
  solver_plugins().insert(path);
}

void load_solver_plugin_dir(Registry<SolverInfo>& registry) {
  const char* env = std::getenv("AREABENCH_PLUGIN_DIR");
  if (!env) return;
  const std::string list = env;
  for (std::size_t start = 0; start <= list.size();) {
    const std::size_t end = std::min(list.find(':', start), list.size());
    if (end > start) {
      const fs::path dir = list.substr(start, end - start);
      std::error_code ec;
      std::vector<std::string> files;
      for (fs::directory_iterator it(dir, ec), last; !ec && it != last; it.increment(ec))
        if (is_solver_plugin_file_name(it->path().filename().string())) files.push_back(it->path().string());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) load_solver_plugin(f, registry);
    }
    start = end + 1;
  }
}

std::vector<std::string> loaded_plugins() {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::vector<std::string> v;
  for (const auto& [name, l] : loaded()) v.push_back(l.path);
  for (const auto& path : solver_plugins()) v.push_back(path);
  return v;
}

}  // namespace areabench
