#include "areabench/pe/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <stdexcept>
#include <string>

#include "areabench/pe/range_average.hpp"
#include "interp.hpp"
#include "num.hpp"
#include "prefault.hpp"

namespace areabench::pe {
namespace {

// RAM 1.5 zread on grid points 1..n (1-based out): nodes snapped to I = int(1.5 + z/dz) (a node
// on or above the previous node's point moves just below it), linear in I between nodes,
// constant outside.
void profile_on_grid(const DepthProfile& p, double dz, int n, double* out) {
  std::size_t k = 0;
  int prev_idx = 1;
  double prev_val = p.front().value;
  int idx = std::max(1, static_cast<int>(1.5 + p.front().z_m / dz));
  double val = p.front().value;
  for (int i = 1; i <= n; ++i) {
    while (i > idx && k + 1 < p.size()) {
      ++k;
      prev_idx = idx;
      prev_val = val;
      const double x = 1.5 + p[k].z_m / dz;
      idx = x > 2e9 ? 2000000000 : static_cast<int>(x);
      if (idx <= prev_idx) idx = prev_idx + 1;
      val = p[k].value;
    }
    if (i >= idx) {
      out[i] = val;
    } else if (i <= prev_idx) {
      out[i] = prev_val;
    } else {
      out[i] = prev_val + (i - prev_idx) * (val - prev_val) / (idx - prev_idx);
    }
  }
}

double grid_speed(const SoundSpeedGrid& g, std::size_t ir, double wr, int iz, double wz) {
  const std::size_t nd = g.depths_m.size();
  const std::size_t ir1 = std::min(ir + 1, g.ranges_m.size() - 1);
  const std::size_t iz0 = static_cast<std::size_t>(iz);
  const std::size_t iz1 = std::min(iz0 + 1, nd - 1);
  const double c00 = g.c_mps[ir * nd + iz0], c01 = g.c_mps[ir * nd + iz1];
  const double c10 = g.c_mps[ir1 * nd + iz0], c11 = g.c_mps[ir1 * nd + iz1];
  return (1.0 - wr) * ((1.0 - wz) * c00 + wz * c01) + wr * ((1.0 - wz) * c10 + wz * c11);
}

}  // namespace

Solver::Solver(Problem problem) : problem_(std::move(problem)) {
  validate(problem_);
  const Config& c = problem_.config;
  grid_.dz_m = c.dz_m;
  grid_.dr_m = c.dr_m;
  grid_.nz = static_cast<int>(c.max_depth_m / c.dz_m - 0.5);
  grid_.n = grid_.nz + 2;
  grid_.omega = 2.0 * std::numbers::pi * c.frequency_hz;
  grid_.k0 = grid_.omega / c.c0_mps;
  grid_.n_steps = std::max(1, static_cast<int>(std::ceil(c.max_range_m / c.dr_m - 1e-9)));
  grid_.nzplt = static_cast<int>(c.plot_max_depth_m / c.dz_m - 0.5);
  eta_ = 1.0 / (40.0 * std::numbers::pi * std::log10(std::exp(1.0)));

  const int n = grid_.n;
  for (auto* v : {&cw_, &cb_, &rhob_, &attn_, &alpw_, &ksqw_, &alpb_}) detail::assign_prefaulted(*v, n + 1, 0.0);
  detail::assign_prefaulted(ksqb_, n + 1, cplx(0.0));
  pc_.resize(n);
  mats_.resize(c.pade_terms, n);
  starter_.resize(1, n);
  detail::assign_prefaulted(u_, n + 1, cplx(0.0));
  detail::assign_prefaulted(v_, n + 1, cplx(0.0));
  detail::assign_prefaulted(u_prev_, n + 1, cplx(0.0));
  bathy_ = problem_.environment.bathymetry;
  bathy_.push_back({std::max(2.0 * c.max_range_m, bathy_.back().range_m + c.dr_m), bathy_.back().depth_m});
  set_water_field(problem_.environment.water_field);
  pade_division_ = PadeCoefficients{{cplx(0.0)}, {cplx(-1.0)}};
  pade_self_ = pade_coefficients(c.pade_terms, c.stability_constraints, PadeKind::kSelfStarter, grid_.k0, c.dr_m);
  pade_prop_ = pade_coefficients(c.pade_terms, c.stability_constraints, PadeKind::kPropagator, grid_.k0, c.dr_m);
  pade_prop0_ = pade_coefficients(c.pade_terms, 0, PadeKind::kPropagator, grid_.k0, c.dr_m);
}

void Solver::set_water_field(WaterField field) {
  WaterField old = std::move(problem_.environment.water_field);
  problem_.environment.water_field = std::move(field);
  try {
    validate(problem_);
  } catch (...) {
    problem_.environment.water_field = std::move(old);
    throw;
  }
  has_field_ = !std::holds_alternative<std::monostate>(problem_.environment.water_field);
  wz_idx_.assign(grid_.n + 1, 0);
  wz_w_.assign(grid_.n + 1, 0.0);
  if (const auto* g = std::get_if<SoundSpeedGrid>(&problem_.environment.water_field)) {
    for (int i = 1; i <= grid_.n; ++i) {
      std::size_t k;
      double w;
      detail::bracket(g->depths_m, grid_.depth(i), k, w);
      wz_idx_[i] = static_cast<int>(k);
      wz_w_[i] = w;
    }
  }
}

void Solver::set_water_grid_values(std::span<const double> c_mps) {
  auto* g = std::get_if<SoundSpeedGrid>(&problem_.environment.water_field);
  if (g == nullptr) throw std::invalid_argument("set_water_grid_values: the water field is not a SoundSpeedGrid");
  if (c_mps.size() != g->c_mps.size())
    throw std::invalid_argument("set_water_grid_values: c_mps has " + std::to_string(c_mps.size()) + " values, expected " +
                                std::to_string(g->c_mps.size()));
  for (std::size_t k = 0; k < c_mps.size(); ++k)
    if (!std::isfinite(c_mps[k]) || !(c_mps[k] > 0.0))
      throw std::invalid_argument("set_water_grid_values: c_mps[" + std::to_string(k) + "] = " + detail::num(c_mps[k]) +
                                  ", expected > 0 m/s");
  std::copy(c_mps.begin(), c_mps.end(), g->c_mps.begin());
}

void Solver::load_profiles(std::size_t set) {
  const RangeProfiles& p = problem_.environment.profiles[set];
  const int n = grid_.n;
  const double dz = grid_.dz_m, c0 = problem_.config.c0_mps, w = grid_.omega, k0 = grid_.k0;
  if (!has_field_) profile_on_grid(p.water_c, dz, n, cw_.data());
  profile_on_grid(p.seabed_c, dz, n, cb_.data());
  profile_on_grid(p.seabed_rho, dz, n, rhob_.data());
  profile_on_grid(p.seabed_attn, dz, n, attn_.data());
  for (int i = 1; i <= n; ++i) {
    if (!has_field_) {
      ksqw_[i] = (w / cw_[i]) * (w / cw_[i]) - k0 * k0;
      alpw_[i] = std::sqrt(cw_[i] / c0);
    }
    const cplx kb = (w / cb_[i]) * cplx(1.0, eta_ * attn_[i]);
    ksqb_[i] = kb * kb - k0 * k0;
    alpb_[i] = std::sqrt(rhob_[i] * cb_[i] / c0);
  }
}

void Solver::eval_water(double r) {
  const double c0 = problem_.config.c0_mps, w = grid_.omega, k0 = grid_.k0;
  const int top = iz_;  // only water points are used
  if (const auto* g = std::get_if<SoundSpeedGrid>(&problem_.environment.water_field)) {
    std::size_t ir;
    double wr;
    detail::bracket(g->ranges_m, r, ir, wr);
    for (int i = 1; i <= top; ++i) cw_[i] = grid_speed(*g, ir, wr, wz_idx_[i], wz_w_[i]);
  } else {
    const auto& f = std::get<SoundSpeedFunction>(problem_.environment.water_field);
    for (int i = 1; i <= top; ++i) {
      const double c = f(r, grid_.depth(i));
      if (!std::isfinite(c) || !(c > 0.0))
        throw std::domain_error("SoundSpeedFunction returned " + detail::num(c) + " m/s at r = " + detail::num(r) +
                                " m, z = " + detail::num(grid_.depth(i)) + " m; expected a finite speed > 0");
      cw_[i] = c;
    }
  }
  for (int i = 1; i <= top; ++i) {
    ksqw_[i] = (w / cw_[i]) * (w / cw_[i]) - k0 * k0;
    alpw_[i] = std::sqrt(cw_[i] / c0);
  }
}

void Solver::update_points(int a, int b) {
  a = std::max(a, 1);
  b = std::min(b, grid_.n);
  for (int i = a; i <= b; ++i) {
    if (i <= iz_) {
      pc_.f1[i] = 1.0 / alpw_[i];
      pc_.f2[i] = 1.0;
      pc_.f3[i] = alpw_[i];
      pc_.ksq[i] = ksqw_[i];
    } else {
      pc_.f1[i] = rhob_[i] / alpb_[i];
      pc_.f2[i] = 1.0 / rhob_[i];
      pc_.f3[i] = alpb_[i];
      pc_.ksq[i] = ksqb_[i];
    }
  }
}

void Solver::rebuild(int a, int b) {
  // Row I depends on points I-1..I+1; the rows between the changed ones and the pivot row
  // iz+1 must be re-factored too.
  const int i1 = std::max(2, std::min(a - 1, iz_ + 1));
  const int i2 = std::min(grid_.n - 1, std::max(b + 1, iz_ + 1));
  mats_.assemble(pc_, pade_, grid_.k0, grid_.dz_m, iz_, i1, i2);
}

void Solver::march_stages(int phase, const StageMatrices& m) {
  for (int j = 0; j < m.terms(); ++j) {
    if (observer_ != nullptr) {
      std::copy(u_.begin(), u_.end(), u_prev_.begin());
      m.apply_stage(j, u_.data(), v_.data());
      observer_->on_stage(phase, j, m, u_prev_.data(), u_.data());
    } else {
      m.apply_stage(j, u_.data(), v_.data());
    }
  }
}

void Solver::start() {
  const Config& c = problem_.config;
  const int n = grid_.n;
  const double dz = grid_.dz_m, k0 = grid_.k0;
  step_ = 0;
  ib_ = 0;
  next_set_ = 1;
  ns_ = c.stability_constraints;
  rs_ = c.stability_range_m < c.dr_m ? std::numeric_limits<double>::infinity() : c.stability_range_m;
  iz_ = std::clamp(static_cast<int>(1.0 + bathy_.front().depth_m / dz), 2, grid_.nz);
  load_profiles(0);
  if (has_field_) eval_water(0.0);
  update_points(1, n);

  // Delta-function source split between points is and is+1 (RAM selfs).
  std::fill(u_.begin(), u_.end(), cplx(0.0));
  const double si = 1.0 + c.source_depth_m / dz;
  const int is = static_cast<int>(si);
  const double dis = si - is;
  const double amp = std::sqrt(2.0 * std::numbers::pi / k0) / (dz * alpw_[is]);
  // A source shallower than dz (is = 1): point 1 is the pressure-release surface, where the
  // field vanishes, so the delta keeps only its share on point 2 (the field of a near-surface
  // source then scales with its depth, as its surface image requires).
  u_[is] = is >= 2 ? (1.0 - dis) * amp : 0.0;
  u_[is + 1] = dis * amp;
  if (observer_ != nullptr) observer_->on_source(u_);

  // Divide by (1-X)^2 for a smooth right side, then apply
  // (1-X)^2 (1+X)^{-1/4} exp(i k0 dr (sqrt(1+X)-1)) (Collins 1992 self-starter).
  starter_.assemble(pc_, pade_division_, k0, dz, iz_, 2, n - 1);
  march_stages(0, starter_);
  march_stages(0, starter_);
  pade_ = pade_self_;  // ns_ = c.stability_constraints here; copies reuse pade_'s storage
  mats_.assemble(pc_, pade_, k0, dz, iz_, 2, n - 1);
  march_stages(1, mats_);

  pade_ = pade_prop_;
  mats_.assemble(pc_, pade_, k0, dz, iz_, 2, n - 1);
  step_ = 1;
}

void Solver::step() {
  if (step_ < 1) throw std::logic_error("Solver::step: call start() first");
  const Config& c = problem_.config;
  const double dr = c.dr_m, dz = grid_.dz_m;
  const double r = step_ * dr;
  int a = grid_.n + 1, b = 0;

  // Bathymetry at mid-step (RAM updat).
  const int jz = iz_;
  while (ib_ + 2 < bathy_.size() && r >= bathy_[ib_ + 1].range_m) ++ib_;
  const BathymetryPoint& b0 = bathy_[ib_];
  const BathymetryPoint& b1 = bathy_[ib_ + 1];
  const double zb = b0.depth_m + (r + 0.5 * dr - b0.range_m) * (b1.depth_m - b0.depth_m) / (b1.range_m - b0.range_m);
  iz_ = std::clamp(static_cast<int>(1.0 + zb / dz), 2, grid_.nz);
  if (iz_ != jz) {
    a = std::min(iz_, jz) + 1;
    b = std::max(iz_, jz);
  }
  bool full = false;
  const auto& sets = problem_.environment.profiles;
  while (next_set_ < sets.size() && r >= sets[next_set_].range_m) {
    load_profiles(next_set_++);
    full = true;
  }
  if (has_field_) {
    eval_water(r + 0.5 * dr);
    a = 1;
    b = std::max(b, iz_);
  }
  if (r >= rs_) {
    ns_ = 0;
    rs_ = std::numeric_limits<double>::infinity();
    pade_ = pade_prop0_;
    full = true;
  }
  if (full) {
    update_points(1, grid_.n);
    rebuild(1, grid_.n);
  } else if (a <= b) {
    update_points(a, b);
    rebuild(a, b);
  }
  march_stages(2, mats_);
  ++step_;
}

DepthSampler Solver::sampler(double z) const {
  const double zbot = (grid_.n - 1) * grid_.dz_m;
  if (!std::isfinite(z) || z < 0.0 || !(z < zbot))
    throw std::invalid_argument("receiver depth " + detail::num(z) + " m: expected a depth in [0, " + detail::num(zbot) +
                                ") m (inside the grid)");
  const double ri = 1.0 + z / grid_.dz_m;
  DepthSampler s;
  s.i = std::min(static_cast<int>(ri), grid_.n - 1);
  s.w = ri - s.i;
  return s;
}

double Solver::intensity(const DepthSampler& s) const { return std::norm(psi(s)) / range(); }

Result Solver::run(const OutputRequest& request) {
  Result out;
  run(request, out);
  return out;
}

void Solver::run(const OutputRequest& req, Result& out) {
  const Config& c = problem_.config;
  const int ns = grid_.n_steps;
  const double dr = grid_.dr_m;
  constexpr double kEps = 1e-20;  // RAM's guard inside the logarithm

  // Receivers and windows, prepared before the march so a bad request fails early. The
  // windows depend on the receiver ranges and α only: kept from the last run when they match.
  std::vector<DepthSampler>& rd = run_rd_;
  rd.clear();
  for (double z : req.receiver_depths_m) rd.push_back(sampler(z));
  if (req.receiver_ranges_m != win_ranges_ || req.range_average_alpha != win_alpha_ || req.range_average_nsigma != win_nsigma_) {
    win_ranges_.clear();  // invalid until the windows are complete (a bad range throws)
    win_tl_.clear();
    win_tlr_.clear();
    for (double r0 : req.receiver_ranges_m) {
      win_tl_.push_back(interpolation_window(r0, dr, ns));
      if (req.range_average_alpha > 0.0)
        win_tlr_.push_back(range_average_window(r0, req.range_average_alpha, req.range_average_nsigma, dr, ns));
    }
    win_ranges_ = req.receiver_ranges_m;
    win_alpha_ = req.range_average_alpha;
    win_nsigma_ = req.range_average_nsigma;
  }
  const std::vector<RangeWindow>& w_tl = win_tl_;
  const std::vector<RangeWindow>& w_tlr = win_tlr_;
  const DepthSampler line = sampler(c.receiver_depth_m);
  std::vector<int>& snap_k = run_snap_k_;
  snap_k.clear();
  for (double r : req.field_ranges_m) snap_k.push_back(std::clamp(static_cast<int>(std::lround(r / dr)), 1, ns));

  out.line_range_m.clear();
  out.line_tl_db.clear();
  out.grid_range_m.clear();
  out.grid_depth_m.clear();
  std::vector<int>& gpts = run_gpts_;
  gpts.clear();
  if (req.ram_grid)
    for (int i = c.ndz; i <= grid_.nzplt; i += c.ndz) {
      gpts.push_back(i);
      out.grid_depth_m.push_back(grid_.depth(i));
    }
  const int n_grid_r = req.ram_grid ? ns / c.ndr : 0;
  out.grid_tl_db.resize(static_cast<Eigen::Index>(gpts.size()), n_grid_r);
  if (req.ram_line) {
    out.line_range_m.reserve(ns);
    out.line_tl_db.reserve(ns);
  }
  out.grid_range_m.reserve(n_grid_r);
  out.fields.resize(snap_k.size());  // every snapshot is overwritten by record()
  const std::size_t nd = rd.size();
  std::vector<double>& ihist = run_ihist_;
  ihist.resize(nd * static_cast<std::size_t>(ns));  // every entry is written by record(1..ns)

  auto record = [&](int k) {
    const double r = k * dr;
    if (req.ram_line && (!req.line_every_ndr || k % c.ndr == 0)) {
      out.line_range_m.push_back(r);
      out.line_tl_db.push_back(-20.0 * std::log10(std::abs(psi(line)) + kEps) + 10.0 * std::log10(r));
    }
    if (req.ram_grid && k % c.ndr == 0) {
      const int col = k / c.ndr - 1;
      out.grid_range_m.push_back(r);
      for (std::size_t g = 0; g < gpts.size(); ++g)
        out.grid_tl_db(static_cast<Eigen::Index>(g), col) =
            -20.0 * std::log10(std::abs(psi(gpts[g])) + kEps) + 10.0 * std::log10(r);
    }
    for (std::size_t d = 0; d < nd; ++d) ihist[(k - 1) * nd + d] = std::norm(psi(rd[d])) / r;
    for (std::size_t s = 0; s < snap_k.size(); ++s)
      if (snap_k[s] == k) {
        out.fields[s].range_m = r;
        out.fields[s].psi.resize(grid_.n);
        for (int i = 1; i <= grid_.n; ++i) out.fields[s].psi[i - 1] = psi(i);
      }
  };

  start();
  record(1);
  while (!done()) {
    step();
    record(step_);
  }

  auto reduce = [&](const std::vector<RangeWindow>& ws, Eigen::MatrixXd& m) {
    m.resize(static_cast<Eigen::Index>(nd), static_cast<Eigen::Index>(ws.size()));
    for (std::size_t q = 0; q < ws.size(); ++q)
      for (std::size_t d = 0; d < nd; ++d) {
        double s = 0.0;
        for (std::size_t t = 0; t < ws[q].weights.size(); ++t) s += ws[q].weights[t] * ihist[(ws[q].k_first - 1 + t) * nd + d];
        m(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(q)) = -10.0 * std::log10(std::max(s, 1e-300));
      }
  };
  reduce(w_tl, out.tl_db);
  if (req.range_average_alpha > 0.0)
    reduce(w_tlr, out.tlr_db);
  else
    out.tlr_db.resize(0, 0);
}

}  // namespace areabench::pe
