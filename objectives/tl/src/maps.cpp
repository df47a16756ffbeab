#include "areabench/tl/maps.hpp"

#include "areabench/limits.hpp"

#include "areabench/tl/linear_tl.hpp"
#include "areabench/tl/mc_tl.hpp"

namespace areabench::tl {

TlMaps prior_maps(const Instance& inst, int mc_realizations, std::uint64_t seed, int threads,
                  const JacobianOptions& jac) {
  if (mc_realizations > 0)
    check_mc_options("tl maps: " + std::to_string(mc_realizations) + " MC prior realizations (--tl-maps-mc)",
                     mc_realizations, pe_march_ops(inst), 2.0 * mc_realizations * tl_point_bound(inst));
  TlMaps m;
  JacobianOptions o = jac;
  o.threads = threads;
  o.store = Store::Dense;  // the maps are per TL point: they need A's rows
  o.field = Field::Tl;
  const LinearTlObjective lin_tl(inst, o);
  o.field = Field::Tlr;
  const LinearTlObjective lin_tlr(inst, o);
  m.grid = lin_tlr.setup().grid;
  m.unit = lin_tlr.unit();
  m.tl0_db = lin_tl.jacobian().value0_db;
  m.tlr0_db = lin_tlr.jacobian().value0_db;
  m.linear_var_tl = lin_tl.prior_variance_map();
  m.linear_var_tlr = lin_tlr.prior_variance_map();
  m.linear_total_tl = lin_tl.prior_total();
  m.linear_total_tlr = lin_tlr.prior_total();
  if (mc_realizations > 0) {
    McOptions mo;
    mo.seed = seed;
    mo.threads = threads;
    const MonteCarloTl mc(inst, mo);
    mc.prior(mc_realizations, Field::Tlr, false, &m.mc_var_tl, &m.mc_var_tlr);
    m.mc_realizations = mc_realizations;
    m.mc_total_tl = m.grid.weights.dot(m.mc_var_tl);
    m.mc_total_tlr = m.grid.weights.dot(m.mc_var_tlr);
  }
  return m;
}

}  // namespace areabench::tl
