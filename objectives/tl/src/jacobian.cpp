#include "areabench/tl/jacobian.hpp"

#include "areabench/parallel.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

#include "areabench/pe/tangent.hpp"
#include "areabench/errors.hpp"
#include "areabench/fileio.hpp"
#include "areabench/format.hpp"
#include "areabench/limits.hpp"

namespace areabench::tl {

const char* to_string(Field f) { return f == Field::Tlr ? "tlr" : "tl"; }
const char* to_string(Method m) { return m == Method::Tangent ? "tangent" : "fd"; }
const char* to_string(Store s) { return s == Store::Auto ? "auto" : s == Store::Dense ? "dense" : "gram"; }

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

// Accumulates M = AᵀWA from the rows of each closed receiver range, in blocks of kRows rows
// (a rank-k update of M's lower triangle, restricted to the leading columns that are non-zero:
// the model's SVP points are in range order and a range's rows vanish beyond its TLr window).
class GramSink final : public pe::TangentRowSink {
 public:
  GramSink(const TlGrid& G, const oa::OaModel& model) : G_(G), model_(model), n_(model.size()) {
    at_range_.resize(G.ranges_m.size());
    for (int p = 0; p < G.size(); ++p) at_range_[G.range_index[p]].push_back(p);
    M.setZero(n_, n_);
    value0.setZero(G.size());
    buf_.resize(n_, kRows);
  }
  void on_range(int q, const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::MatrixXd>& D) override {
    for (int p : at_range_[q]) {
      const int d = G_.depth_index[p];
      value0[p] = v[d];
      const double sw = std::sqrt(G_.weights[p]);
      auto col = buf_.col(used_);
      int last = -1;
      for (int j = 0; j < n_; ++j) {
        col[j] = sw * D(d, model_.svp_grid_index(j));
        if (col[j] != 0.0) last = j;
      }
      jmax_ = std::max(jmax_, last + 1);
      if (++used_ == kRows) flush();
    }
  }
  void flush() {
    if (used_ > 0 && jmax_ > 0)
      M.topLeftCorner(jmax_, jmax_).selfadjointView<Eigen::Lower>().rankUpdate(buf_.topLeftCorner(jmax_, used_));
    used_ = 0;
    jmax_ = 0;
  }
  Eigen::MatrixXd M;  // lower triangle
  Eigen::VectorXd value0;

 private:
  static constexpr int kRows = 256;
  const TlGrid& G_;
  const oa::OaModel& model_;
  int n_;
  std::vector<std::vector<int>> at_range_;
  Eigen::MatrixXd buf_;  // n x kRows: rows of W^½ A as columns
  int used_ = 0, jmax_ = 0;
};

// ---- disk format: magic, key length + key, q, n, value0 (q), A column-major (q·n), doubles LE.
// A gram file (its key ends in "|store=gram") holds F (n x n) in place of A, with rows = n.
constexpr char kMagic[8] = {'A', 'B', 'T', 'L', 'J', 'A', 'C', '1'};

bool read_cache(const std::string& path, const std::string& key, int q, int n, bool gram, Jacobian& J) {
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
  // A gram file's q field is F's row count, n; value0 still has the q TL points.
  const int rows = gram ? n : q;
  if (!in.read(reinterpret_cast<char*>(&qq), 4) || !in.read(reinterpret_cast<char*>(&nn), 4) || qq != rows || nn != n)
    return false;
  if (!in.read(reinterpret_cast<char*>(&secs), sizeof secs)) return false;
  J.value0_db.resize(q);
  J.gram = gram;
  Eigen::MatrixXd& X = gram ? J.F : J.A;
  X.resize(rows, n);
  if (!in.read(reinterpret_cast<char*>(J.value0_db.data()), static_cast<std::streamsize>(sizeof(double) * q)))
    return false;
  if (!in.read(reinterpret_cast<char*>(X.data()), static_cast<std::streamsize>(sizeof(double) * rows * n)))
    return false;
  J.seconds = secs;
  return true;
}

// By core's one writer (areabench/fileio.hpp: atomic, a link or device at the path is refused).
// Failures are not fatal (no cache), but said on stderr.
void write_cache(const std::string& path, const Jacobian& J) {
  const std::uint64_t klen = J.key.size();
  const Eigen::MatrixXd& X = J.gram ? J.F : J.A;
  const std::int32_t q = static_cast<std::int32_t>(X.rows()), n = static_cast<std::int32_t>(X.cols());
  const std::size_t nv = static_cast<std::size_t>(J.value0_db.size());
  auto bytes = [](const void* p, std::size_t size) { return std::string_view(static_cast<const char*>(p), size); };
  try {
    AtomicOutput out(path, "TL Jacobian cache");
    out.write(bytes(kMagic, 8));
    out.write(bytes(&klen, sizeof klen));
    out.write(J.key);
    out.write(bytes(&q, 4));
    out.write(bytes(&n, 4));
    out.write(bytes(&J.seconds, sizeof J.seconds));
    out.write(bytes(J.value0_db.data(), sizeof(double) * nv));
    out.write(bytes(X.data(), sizeof(double) * static_cast<std::size_t>(q) * static_cast<std::size_t>(n)));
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

Eigen::MatrixXd gram_factor(Eigen::MatrixXd M) {
  const Eigen::Index n = M.rows();
  // Zero columns of A give zero rows/columns of M: a unit pivot there, and a zero row of F.
  std::vector<Eigen::Index> zero;
  for (Eigen::Index i = 0; i < n; ++i)
    if (M(i, i) == 0.0) {
      zero.push_back(i);
      M(i, i) = 1.0;
    }
  const Eigen::VectorXd diag = M.diagonal();
  M.triangularView<Eigen::StrictlyUpper>() = M.transpose();  // a copy the in-place factor leaves alone
  // M is positive semi-definite and, summed in floating point, indefinite by rounding where A has
  // (nearly) dependent columns (q < n, or SVP points the TL hardly sees). Then the Cholesky of
  // M + δI with δ = 2^k·n·ε·max diag(M), the smallest k that succeeds: δ is the size of M's own
  // rounding error, and FᵀF - M = δI changes the reduction by δ·tr(UR). F's columns keep the
  // norms √(M_ii + δ), so G Fᵀ has no cancellation (a clamped LDLᵀ gives F huge entries instead).
  const double eps = std::numeric_limits<double>::epsilon();
  const double dmax = diag.size() > 0 ? diag.maxCoeff() : 0.0;
  for (int k = 0;; ++k) {
    const double delta = k == 0 ? 0.0 : std::ldexp(static_cast<double>(n) * eps * dmax, k - 1);
    M.diagonal() = diag.array() + delta;
    for (Eigen::Index i : zero) M(i, i) = 1.0;
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(M);
    if (llt.info() == Eigen::Success) break;
    if (k > 60) throw std::runtime_error("gram_factor: AᵀWA is not positive semi-definite (Cholesky fails at any shift)");
    M.triangularView<Eigen::StrictlyLower>() = M.transpose();  // restore the lower triangle
  }
  M.triangularView<Eigen::StrictlyUpper>() = M.transpose();  // F = Lᵀ
  M.triangularView<Eigen::StrictlyLower>().setZero();
  for (Eigen::Index i : zero) M(i, i) = 0.0;
  return M;
}

Jacobian compute_gram(const Instance& inst, const PeSetup& setup, const oa::OaModel& model, const JacobianOptions& opt) {
  const double t0 = now_s();
  Jacobian J;
  if (opt.method == Method::Tangent) {
    pe::OutputRequest req = setup.request;
    if (opt.field == Field::Tl) req.range_average_alpha = 0.0;
    GramSink sink(setup.grid, model);
    pe::TangentOptions to;
    to.threads = resolve_threads(opt.threads);
    to.sink = &sink;
    (void)pe::tl_jacobian(setup.problem, req, to);
    sink.flush();
    J.value0_db = std::move(sink.value0);
    J.F = gram_factor(std::move(sink.M));
  } else {
    Jacobian D = compute_jacobian(inst, setup, model, opt);
    const Eigen::MatrixXd B = setup.grid.weights.cwiseSqrt().asDiagonal() * D.A;
    D.A.resize(0, 0);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(B.cols(), B.cols());
    M.selfadjointView<Eigen::Lower>().rankUpdate(B.transpose());
    J.value0_db = std::move(D.value0_db);
    J.F = gram_factor(std::move(M));
  }
  J.gram = true;
  J.seconds = now_s() - t0;
  JacobianOptions o = opt;
  o.store = Store::Gram;
  J.key = jacobian_key(inst, setup, o);
  J.source = "computed";
  return J;
}

namespace {
// Receiver ranges whose TLr windows (|r - r0| <= 3·α·r0, pe::OutputRequest::range_average_nsigma)
// contain one march range, at most: TL interpolation needs 2.
double open_ranges(const PeSetup& setup, Field field) {
  const auto& R = setup.grid.ranges_m;
  const double a = field == Field::Tl ? 0.0 : setup.request.range_average_alpha * setup.request.range_average_nsigma;
  int best = 2;
  for (double x : R) {  // a window edge at a receiver range bounds the count (monotone in between)
    const double lo = x / (1.0 + a), hi = a < 1.0 ? x / (1.0 - a) : 1e300;
    const auto c = std::upper_bound(R.begin(), R.end(), hi) - std::lower_bound(R.begin(), R.end(), lo);
    best = std::max(best, static_cast<int>(c) + 2);
  }
  return std::min<double>(best, static_cast<double>(R.size()));
}
double state_bytes(const PeSetup& setup, const oa::OaModel& model) {
  // One complex tangent state per column that starts (at most the model's SVP points), PE depth points.
  const double npe = setup.problem.config.max_depth_m / setup.problem.config.dz_m + 2;
  return 16.0 * model.size() * npe;
}
}  // namespace

double dense_memory_bytes(const PeSetup& setup, const oa::OaModel& model) {
  const auto& G = setup.grid;
  const double rect = static_cast<double>(G.ranges_m.size()) * G.depths_m.size();
  const auto& g = std::get<pe::SoundSpeedGrid>(setup.problem.environment.water_field);
  // The march's rows and their copy (receiver grid x SVP grid nodes), A and W^½ A (q x n).
  return 8.0 * (2.0 * rect * g.c_mps.size() + 2.0 * G.size() * model.size()) + state_bytes(setup, model);
}

double gram_memory_bytes(const PeSetup& setup, const oa::OaModel& model, Field field) {
  const auto& G = setup.grid;
  const auto& g = std::get<pe::SoundSpeedGrid>(setup.problem.environment.water_field);
  const double n = model.size();
  return 8.0 * (2.0 * n * n + n * 256 + open_ranges(setup, field) * G.depths_m.size() * g.c_mps.size()) +
         state_bytes(setup, model);
}

Store resolve_store(const PeSetup& setup, const oa::OaModel& model, const JacobianOptions& opt) {
  if (opt.store != Store::Auto) return opt.store;
  return dense_memory_bytes(setup, model) <= limits().max_memory_mb * 1024.0 * 1024.0 ? Store::Dense : Store::Gram;
}

std::string jacobian_key(const Instance& inst, const PeSetup& setup, const JacobianOptions& opt) {
  char step[64];
  std::snprintf(step, sizeof step, "%.17g", opt.step_m_s);
  std::string k = std::string(kCodeVersion) + "|instance=" + inst.content_hash + "|" + setup.describe() +
                  "|field=" + to_string(opt.field) + "|method=" + to_string(opt.method);
  if (opt.method == Method::CentralDifference) k += opt.sigma_step ? "|step=sigma" : std::string("|step=") + step;
  if (opt.store == Store::Gram) k += "|store=gram";  // dense keys (and files) as before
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
                                         const JacobianOptions& opt_in) {
  JacobianOptions opt = opt_in;
  opt.store = resolve_store(setup, model, opt_in);
  const bool gram = opt.store == Store::Gram;
  auto compute = [&] { return gram ? compute_gram(inst, setup, model, opt) : compute_jacobian(inst, setup, model, opt); };
  if (!opt.use_cache) return std::make_shared<const Jacobian>(compute());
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
  if (read_cache(path, key, setup.grid.size(), model.size(), gram, *J)) {
    J->key = key;
    J->source = "disk";
  } else {
    // Seconds to minutes: say so, on stderr (stdout may carry JSON).
    std::fprintf(stderr, "areabench: computing the TL Jacobian A (%d TL points x %d SVP points, %s%s) for '%s'; cached in %s\n",
                 static_cast<int>(setup.grid.size()), static_cast<int>(model.size()), to_string(opt.method),
                 gram ? ", stored as its n x n Gram factor" : "", inst.name.c_str(), dir.c_str());
    *J = compute();
    write_cache(path, *J);
  }
  std::shared_ptr<const Jacobian> out = J;
  std::lock_guard<std::mutex> lk(mu);
  memory[mkey] = out;
  return out;
}

}  // namespace areabench::tl
