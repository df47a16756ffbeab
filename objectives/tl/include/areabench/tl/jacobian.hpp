#pragma once
// A = ∂TLr/∂c (or ∂TL/∂c), thesis Eq. 5.28-5.30: rows = TL points of the TL grid, columns = the
// SVP points of oa::OaModel (the SVP-grid nodes in the water), unit dB/(m/s). A perturbation of
// c at SVP point j is the bilinear hat function of that grid node in the PE water field.
//
// Methods:
// - Tangent: forward-mode PE (pe::tl_jacobian) differentiating the march itself; each column
//   starts at the range where its hat function begins. Exact derivative of the discrete PE.
// - CentralDifference: (f(c̄ + h e_j) - f(c̄ - h e_j)) / 2h, two PE runs per SVP point
//   (Eq. 5.30). With sigma_step the step is h_j = σ_j as in the thesis: that is a secant over
//   ±σ_j, not the derivative, and differs from it wherever TL is non-linear on that scale.
// Both use `threads` worker threads (one pe::Solver each for finite differences).
//
// Storage (issue 25): every use of A in the linearised-TL objectives goes through B = W^½ A and
// only through BᵀB = AᵀWA (the OA forms ||L⁻¹ G Bᵀ||², tr(B Λ Bᵀ) and ||B||²_F). Store::Gram
// keeps an n x n factor F with FᵀF = AᵀWA instead of the q x n matrix A: the tangent march
// streams each receiver range's rows into AᵀWA once its TLr window has closed (peak memory: the
// open windows' rows, not q x n) and the rows are dropped. Store::Auto is Dense where the dense
// estimate (gram_memory_bytes) fits AREABENCH_MAX_MEMORY_MB, Gram otherwise.
//
// Cache: jacobian() keeps results in memory (per process) and on disk, keyed by a hash of
// everything A depends on (instance content hash, the derived PE set-up, field, method, step and
// kCodeVersion). Directory: options.cache_dir, else $AREABENCH_CACHE_DIR, else
// $XDG_CACHE_HOME/areabench, else ~/.cache/areabench; a computation is announced on stderr. A
// folder named by options.cache_dir or $AREABENCH_CACHE_DIR must have an existing parent (only its
// last level is created; InputError otherwise); creating a cache folder is announced on stderr.
// Files are written by areabench::AtomicOutput (temporary, rename), so a concurrent reader sees a
// whole file or none; an unreadable, mismatched or non-regular file is recomputed.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "areabench/oa/oa.hpp"
#include "areabench/tl/setup.hpp"

namespace areabench::tl {

inline constexpr const char* kCodeVersion = "areabench-tl-jacobian 1 (pe split-step Pade, RAM 1.5 semantics)";

enum class Field { Tlr, Tl };
enum class Method { Tangent, CentralDifference };
enum class Store { Auto, Dense, Gram };
const char* to_string(Field f);
const char* to_string(Method m);
const char* to_string(Store s);

struct JacobianOptions {
  Field field = Field::Tlr;
  Method method = Method::Tangent;
  double step_m_s = 1e-3;   // finite-difference step h, m/s (> 0)
  bool sigma_step = false;  // finite differences with h_j = σ_j (thesis): a secant
  int threads = 0;          // 0: std::thread::hardware_concurrency()
  bool use_cache = true;
  std::string cache_dir;
  Store store = Store::Auto;
};

struct Jacobian {
  Eigen::MatrixXd A;          // q x n, dB/(m/s); empty when gram
  bool gram = false;          // Store::Gram: F instead of A
  Eigen::MatrixXd F;          // n x n (upper triangular up to a column permutation), FᵀF = AᵀWA, dB·m/(m/s)
  Eigen::VectorXd value0_db;  // TLr0 (or TL0) at the TL points, principal estimate
  std::string key;            // canonical key text (hash input)
  std::string source;         // "computed" or "disk" (where this process got it first)
  double seconds = 0;         // wall time to compute (as computed, also when loaded)
};

int resolve_threads(int threads);

// Computes A without any cache.
Jacobian compute_jacobian(const Instance& inst, const PeSetup& setup, const oa::OaModel& model,
                          const JacobianOptions& opt);

// F with FᵀF = AᵀWA (W = setup.grid.weights), A never held whole: method=tangent streams the
// march's rows (pe::TangentRowSink); method=fd computes A first. Store field of opt ignored.
Jacobian compute_gram(const Instance& inst, const PeSetup& setup, const oa::OaModel& model, const JacobianOptions& opt);

// An upper-triangular F (n x n) with FᵀF = M + δI for a symmetric positive semi-definite M
// (lower triangle read), in place by Cholesky; zero rows/columns of M stay zero. δ = 0 where the
// Cholesky succeeds, else the smallest 2^k·n·ε·max diag(M) for which it does (M indefinite by
// rounding: nearly dependent columns of A); the reduction then moves by δ·tr(UR).
Eigen::MatrixXd gram_factor(Eigen::MatrixXd M);

// Estimated peak bytes of the two stores for this set-up (the tangent march's column states
// included): dense 4 copies of q x n plus states; gram 2 n x n, the rows of the widest set of
// open TLr windows (nd x SVP grid nodes each) and the states.
double dense_memory_bytes(const PeSetup& setup, const oa::OaModel& model);
double gram_memory_bytes(const PeSetup& setup, const oa::OaModel& model, Field field);
// Store::Auto resolved for this set-up (Dense where its estimate fits the memory limit).
Store resolve_store(const PeSetup& setup, const oa::OaModel& model, const JacobianOptions& opt);

// Cached (memory, then disk, then computed and stored). Thread-safe. opt.store = Gram (or Auto
// resolving to it) gives a gram Jacobian (its own key and file).
std::shared_ptr<const Jacobian> jacobian(const Instance& inst, const PeSetup& setup, const oa::OaModel& model,
                                         const JacobianOptions& opt);

std::string jacobian_key(const Instance& inst, const PeSetup& setup, const JacobianOptions& opt);
std::string cache_directory(const JacobianOptions& opt);
// Hex FNV-1a 64 of the key: the file is <cache dir>/A-<hash>.bin.
std::string key_hash(const std::string& key);

}  // namespace areabench::tl
