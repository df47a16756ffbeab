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
const char* to_string(Field f);
const char* to_string(Method m);

struct JacobianOptions {
  Field field = Field::Tlr;
  Method method = Method::Tangent;
  double step_m_s = 1e-3;   // finite-difference step h, m/s (> 0)
  bool sigma_step = false;  // finite differences with h_j = σ_j (thesis): a secant
  int threads = 0;          // 0: std::thread::hardware_concurrency()
  bool use_cache = true;
  std::string cache_dir;
};

struct Jacobian {
  Eigen::MatrixXd A;          // q x n, dB/(m/s)
  Eigen::VectorXd value0_db;  // TLr0 (or TL0) at the TL points, principal estimate
  std::string key;            // canonical key text (hash input)
  std::string source;         // "computed" or "disk" (where this process got it first)
  double seconds = 0;         // wall time to compute (as computed, also when loaded)
};

int resolve_threads(int threads);

// Computes A without any cache.
Jacobian compute_jacobian(const Instance& inst, const PeSetup& setup, const oa::OaModel& model,
                          const JacobianOptions& opt);

// Cached (memory, then disk, then computed and stored). Thread-safe.
std::shared_ptr<const Jacobian> jacobian(const Instance& inst, const PeSetup& setup, const oa::OaModel& model,
                                         const JacobianOptions& opt);

std::string jacobian_key(const Instance& inst, const PeSetup& setup, const JacobianOptions& opt);
std::string cache_directory(const JacobianOptions& opt);
// Hex FNV-1a 64 of the key: the file is <cache dir>/A-<hash>.bin.
std::string key_hash(const std::string& key);

}  // namespace areabench::tl
