#include "areabench/tl/jacobian.hpp"

#include "areabench/parallel.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

#include "areabench/pe/tangent.hpp"
#include "areabench/errors.hpp"
#include "areabench/fileio.hpp"
#include "areabench/format.hpp"

namespace areabench::tl {

const char* to_string(Field f) { return f == Field::Tlr ? "tlr" : "tl"; }
const char* to_string(Method m) { return m == Method::Tangent ? "tangent" : "fd"; }

int resolve_threads(int threads) { return resolve_thread_count(threads); }

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Eigen::VectorXd field_of(const TlField& f, Field which) { return which == Field::Tlr ? f.tlr_db : f.tl_db; }

Jacobian central_differences(const PeSetup& setup, const oa::OaModel& model, const JacobianOptions& opt) {
  const int n = model.size(), q = setup.grid.size();
  const auto& g0 = std::get<pe::SoundSpeedGrid>(setup.problem.environment.water_field);
  Jacobian J;
  J.A.resize(q, n);
  {
    pe::Solver s(setup.problem);
    pe::Result r;
    J.value0_db = field_of(solve_tl(s, setup, g0.c_mps, r), opt.field);
  }
  // One PE solver and one perturbed copy of the field per thread; a job is one column j.
  struct Worker {
    pe::Solver s;
    pe::Result r;
    std::vector<double> c;
  };
  parallel_jobs(
      n, resolve_threads(opt.threads), [&] { return Worker{pe::Solver(setup.problem), pe::Result{}, g0.c_mps}; },
      [&](Worker& w, int j) {
        const int k = model.svp_grid_index(j);
        const double h = opt.sigma_step ? model.sigma()[j] : opt.step_m_s;
        if (!(h > 0)) {  // σ_j = 0: no uncertainty, the column does not matter
          J.A.col(j).setZero();
          return;
        }
        w.c[k] = g0.c_mps[k] + h;
        const Eigen::VectorXd fp = field_of(solve_tl(w.s, setup, w.c, w.r), opt.field);
        w.c[k] = g0.c_mps[k] - h;
        const Eigen::VectorXd fm = field_of(solve_tl(w.s, setup, w.c, w.r), opt.field);
        w.c[k] = g0.c_mps[k];
        J.A.col(j) = (fp - fm) / (2.0 * h);
      });
  return J;
}

Jacobian tangent(const PeSetup& setup, const oa::OaModel& model, const JacobianOptions& opt) {
  pe::OutputRequest req = setup.request;
  if (opt.field == Field::Tl) req.range_average_alpha = 0.0;
  pe::TangentOptions to;
  to.threads = resolve_threads(opt.threads);
  const pe::TlJacobian tj = pe::tl_jacobian(setup.problem, req, to);
  const TlGrid& G = setup.grid;
  const int n = model.size(), q = G.size();
  Jacobian J;
  J.A.resize(q, n);
  J.value0_db.resize(q);
  for (int p = 0; p < q; ++p) {
    const int row = G.rect_index(p);
    J.value0_db[p] = tj.value_db(G.depth_index[p], G.range_index[p]);
    for (int j = 0; j < n; ++j) J.A(p, j) = tj.d_value_dc(row, model.svp_grid_index(j));
  }
  return J;
}

// ---- disk format: magic, key length + key, q, n, value0 (q), A column-major (q·n), doubles LE.
constexpr char kMagic[8] = {'A', 'B', 'T', 'L', 'J', 'A', 'C', '1'};

bool read_cache(const std::string& path, const std::string& key, int q, int n, Jacobian& J) {
  if (path_kind(path) != "a regular file") return false;  // a link, FIFO or device planted there is not read
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char magic[8];
  std::uint64_t klen = 0;
  if (!in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0) return false;
  if (!in.read(reinterpret_cast<char*>(&klen), sizeof klen) || klen != key.size()) return false;
  std::string k(klen, '\0');
  if (!in.read(k.data(), static_cast<std::streamsize>(klen)) || k != key) return false;
  std::int32_t qq = 0, nn = 0;
  double secs = 0;
  if (!in.read(reinterpret_cast<char*>(&qq), 4) || !in.read(reinterpret_cast<char*>(&nn), 4) || qq != q || nn != n)
    return false;
  if (!in.read(reinterpret_cast<char*>(&secs), sizeof secs)) return false;
  J.value0_db.resize(q);
  J.A.resize(q, n);
  if (!in.read(reinterpret_cast<char*>(J.value0_db.data()), static_cast<std::streamsize>(sizeof(double) * q)))
    return false;
  if (!in.read(reinterpret_cast<char*>(J.A.data()), static_cast<std::streamsize>(sizeof(double) * q * n)))
    return false;
  J.seconds = secs;
  return true;
}

// By core's one writer (areabench/fileio.hpp: atomic, a link or device at the path is refused).
// Failures are not fatal (no cache), but said on stderr.
void write_cache(const std::string& path, const Jacobian& J) {
  const std::uint64_t klen = J.key.size();
  const std::int32_t q = static_cast<std::int32_t>(J.A.rows()), n = static_cast<std::int32_t>(J.A.cols());
  auto bytes = [](const void* p, std::size_t size) { return std::string_view(static_cast<const char*>(p), size); };
  try {
    AtomicOutput out(path, "TL Jacobian cache");
    out.write(bytes(kMagic, 8));
    out.write(bytes(&klen, sizeof klen));
    out.write(J.key);
    out.write(bytes(&q, 4));
    out.write(bytes(&n, 4));
    out.write(bytes(&J.seconds, sizeof J.seconds));
    out.write(bytes(J.value0_db.data(), sizeof(double) * static_cast<std::size_t>(q)));
    out.write(bytes(J.A.data(), sizeof(double) * static_cast<std::size_t>(q) * static_cast<std::size_t>(n)));
    out.commit();
  } catch (const InputError& e) {
    std::fprintf(stderr, "areabench: the TL Jacobian is not cached: %s\n", e.what());
  }
}

}  // namespace

Jacobian compute_jacobian(const Instance& inst, const PeSetup& setup, const oa::OaModel& model,
                          const JacobianOptions& opt) {
  if (opt.method == Method::CentralDifference && !opt.sigma_step && !(opt.step_m_s > 0))
    throw std::invalid_argument("finite-difference step " + num(opt.step_m_s) + " m/s: expected > 0");
  const double t0 = now_s();
  Jacobian J = opt.method == Method::Tangent ? tangent(setup, model, opt) : central_differences(setup, model, opt);
  J.seconds = now_s() - t0;
  J.key = jacobian_key(inst, setup, opt);
  J.source = "computed";
  return J;
}

std::string jacobian_key(const Instance& inst, const PeSetup& setup, const JacobianOptions& opt) {
  char step[64];
  std::snprintf(step, sizeof step, "%.17g", opt.step_m_s);
  std::string k = std::string(kCodeVersion) + "|instance=" + inst.content_hash + "|" + setup.describe() +
                  "|field=" + to_string(opt.field) + "|method=" + to_string(opt.method);
  if (opt.method == Method::CentralDifference) k += opt.sigma_step ? "|step=sigma" : std::string("|step=") + step;
  return k;
}

std::string key_hash(const std::string& key) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : key) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string cache_directory(const JacobianOptions& opt) {
  if (!opt.cache_dir.empty()) return opt.cache_dir;
  auto env = [](const char* name) -> std::string {
    const char* e = std::getenv(name);
    return e != nullptr ? e : "";
  };
  if (std::string d = env("AREABENCH_CACHE_DIR"); !d.empty()) return d;
  if (std::string d = env("XDG_CACHE_HOME"); !d.empty()) return d + "/areabench";
  if (std::string d = env("HOME"); !d.empty()) return d + "/.cache/areabench";
  // No home directory (a bare service account): the system temporary directory.
  std::error_code ec;
  const auto tmp = std::filesystem::temp_directory_path(ec);
  return (ec ? std::string("/tmp") : tmp.string()) + "/areabench-cache";
}

static void prepare_cache_directory(const std::string& dir, const JacobianOptions& opt) {
  const bool chosen = !opt.cache_dir.empty() || (std::getenv("AREABENCH_CACHE_DIR") && *std::getenv("AREABENCH_CACHE_DIR"));
  if (chosen) {
    // A folder the user named: only its last level is created (a typo does not grow a tree at
    // the root); InputError (exit 2) otherwise.
    if (ensure_folder(dir, opt.cache_dir.empty() ? "AREABENCH_CACHE_DIR" : "cache_dir"))
      std::fprintf(stderr, "areabench: created the TL Jacobian cache folder %s\n", dir.c_str());
    return;
  }
  // The default under $XDG_CACHE_HOME or ~/.cache: created with its parents, as usual for caches.
  std::error_code ec;
  if (std::filesystem::create_directories(dir, ec))
    std::fprintf(stderr, "areabench: created the TL Jacobian cache folder %s\n", dir.c_str());
}

std::shared_ptr<const Jacobian> jacobian(const Instance& inst, const PeSetup& setup, const oa::OaModel& model,
                                         const JacobianOptions& opt) {
  if (!opt.use_cache) return std::make_shared<const Jacobian>(compute_jacobian(inst, setup, model, opt));
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const Jacobian>> memory;
  // One computation per key at a time; distinct keys may compute concurrently.
  static std::map<std::string, std::shared_ptr<std::mutex>> computing;
  const std::string key = jacobian_key(inst, setup, opt);
  const std::string dir = cache_directory(opt);
  prepare_cache_directory(dir, opt);
  const std::string path = dir + "/A-" + key_hash(key) + ".bin";
  const std::string mkey = path + "|" + key;
  std::shared_ptr<std::mutex> km;
  {
    std::lock_guard<std::mutex> lk(mu);
    if (auto it = memory.find(mkey); it != memory.end()) return it->second;
    auto& slot = computing[mkey];
    if (!slot) slot = std::make_shared<std::mutex>();
    km = slot;
  }
  std::lock_guard<std::mutex> klk(*km);
  {
    std::lock_guard<std::mutex> lk(mu);
    if (auto it = memory.find(mkey); it != memory.end()) return it->second;
  }
  auto J = std::make_shared<Jacobian>();
  if (read_cache(path, key, setup.grid.size(), model.size(), *J)) {
    J->key = key;
    J->source = "disk";
  } else {
    // Seconds to minutes: say so, on stderr (stdout may carry JSON).
    std::fprintf(stderr, "areabench: computing the TL Jacobian A (%d TL points x %d SVP points, %s) for '%s'; cached in %s\n",
                 static_cast<int>(setup.grid.size()), static_cast<int>(model.size()), to_string(opt.method),
                 inst.name.c_str(), dir.c_str());
    *J = compute_jacobian(inst, setup, model, opt);
    write_cache(path, *J);
  }
  std::shared_ptr<const Jacobian> out = J;
  std::lock_guard<std::mutex> lk(mu);
  memory[mkey] = out;
  return out;
}

}  // namespace areabench::tl
