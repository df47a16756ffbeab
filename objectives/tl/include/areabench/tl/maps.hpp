#pragma once
// A-priori TL prediction-uncertainty maps (thesis Fig. 5-6, Ch. 5.4.2) on the TL points:
// linear var = diag(A Λc(-) Aᵀ) for TL and TLr (Eq. 5.29), and the Monte-Carlo sample variance
// over prior realizations c̄ + C1 (Ch. 5.3.2), in dB², with their W_TL-weighted totals.
#include <Eigen/Core>
#include <cstdint>

#include "areabench/instance.hpp"
#include "areabench/tl/jacobian.hpp"
#include "areabench/tl/setup.hpp"

namespace areabench::tl {

struct TlMaps {
  TlGrid grid;
  Eigen::VectorXd tl0_db, tlr0_db;               // principal estimate
  Eigen::VectorXd linear_var_tl, linear_var_tlr; // dB²
  Eigen::VectorXd mc_var_tl, mc_var_tlr;         // dB²; empty when mc_realizations == 0
  int mc_realizations = 0;
  double linear_total_tl = 0, linear_total_tlr = 0, mc_total_tl = 0, mc_total_tlr = 0;  // Σ w var
  std::string unit;  // of the totals
};

// `jac` supplies method/step/cache for A (its field is ignored: both are computed).
TlMaps prior_maps(const Instance& inst, int mc_realizations, std::uint64_t seed, int threads,
                  const JacobianOptions& jac = {});

}  // namespace areabench::tl
