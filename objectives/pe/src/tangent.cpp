#include "areabench/pe/tangent.hpp"

#include <atomic>
#include <barrier>
#include <cmath>
#include <functional>
#include <thread>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "areabench/pe/range_average.hpp"
#include "interp.hpp"

namespace areabench::pe {
namespace {

// Fixed team of threads; run(f) calls f(t) for t = 0..threads-1 (t = 0 on the caller) and returns
// when all are done.
class Team {
 public:
  explicit Team(int threads) : n_(threads), start_(threads), done_(threads) {
    for (int t = 1; t < n_; ++t) workers_.emplace_back([this, t] { loop(t); });
  }
  ~Team() {
    if (n_ == 1) return;
    stop_ = true;
    start_.arrive_and_wait();
    for (auto& w : workers_) w.join();
  }
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;
  int size() const { return n_; }
  void run(const std::function<void(int)>& f) {
    if (n_ == 1) {
      f(0);
      return;
    }
    job_ = &f;
    start_.arrive_and_wait();
    f(0);
    done_.arrive_and_wait();
  }

 private:
  void loop(int t) {
    for (;;) {
      start_.arrive_and_wait();
      if (stop_) return;
      (*job_)(t);
      done_.arrive_and_wait();
    }
  }
  int n_;
  std::barrier<> start_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(int)>* job_ = nullptr;
  std::atomic<bool> stop_{false};
};

class TangentMarch final : public Solver::StageObserver {
 public:
  TangentMarch(Solver& solver, const SoundSpeedGrid& g, const OutputRequest& req, int threads, TangentRowSink* sink)
      : s_(solver), g_(g), n_(solver.grid().n), nd_(static_cast<int>(req.receiver_depths_m.size())), team_(threads), sink_(sink) {
    const int n = n_;
    const int nrz = static_cast<int>(g.depths_m.size());
    const int ncol = static_cast<int>(g.c_mps.size());
    // Depth weights of every grid point (as Solver::set_water_field) and each node's support.
    wz_idx_.assign(n + 1, 0);
    wz_w_.assign(n + 1, 0.0);
    sup_lo_.assign(nrz, n + 1);
    sup_hi_.assign(nrz, 0);
    for (int i = 1; i <= n; ++i) {
      std::size_t k;
      double w;
      detail::bracket(g.depths_m, s_.grid().depth(i), k, w);
      wz_idx_[i] = static_cast<int>(k);
      wz_w_[i] = w;
      for (int b : {static_cast<int>(k), static_cast<int>(k) + 1})
        if (b < nrz) {
          sup_lo_[b] = std::min(sup_lo_[b], i);
          sup_hi_[b] = std::max(sup_hi_[b], i);
        }
    }
    cols_.resize(ncol);
    for (int c = 0; c < ncol; ++c) {
      cols_[c].a = c / nrz;
      cols_[c].b = c % nrz;
    }
    hist_.assign(s_.problem().config.pade_terms + 1, std::vector<cplx>(n + 1));
    scratch_.resize(team_.size());
    for (Scratch& sc : scratch_) {
      for (int b = 0; b < kBlock; ++b) {
        sc.work[b].assign(n + 1, 0.0);
        sc.drow[b].resize(n + 1);
      }
      sc.dalpw.assign(n + 2, 0.0);
      sc.dksq.assign(n + 2, 0.0);
    }
    for (double z : req.receiver_depths_m) recv_.push_back(s_.sampler(z));

    const int ns = s_.grid().n_steps;
    const double dr = s_.grid().dr_m;
    const int nq = static_cast<int>(req.receiver_ranges_m.size());
    cover_.assign(ns + 1, {});
    last_step_.assign(nq, -1);
    for (int q = 0; q < nq; ++q) {
      const double r0 = req.receiver_ranges_m[q];
      const RangeWindow w = req.range_average_alpha > 0.0
                                ? range_average_window(r0, req.range_average_alpha, req.range_average_nsigma, dr, ns)
                                : interpolation_window(r0, dr, ns);
      for (std::size_t t = 0; t < w.weights.size(); ++t)
        if (w.weights[t] != 0.0) {
          cover_[w.k_first + t].push_back({q, w.weights[t]});
          last_step_[q] = static_cast<int>(w.k_first + t);
        }
    }
    ir_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nd_) * nq);
    if (sink_ == nullptr) {
      dir_ = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(nd_) * nq, ncol);
    } else {
      slot_of_.assign(nq, -1);
      ncol_ = ncol;
    }
    di_.resize(nd_);
  }

  void on_source(const std::vector<cplx>& u0) override {
    // u0 ∝ 1/alpw(is) at points is, is+1 (both scaled by alpw(is)).
    re_ = 0.0;
    const double si = 1.0 + s_.problem().config.source_depth_m / s_.grid().dz_m;
    const int is = static_cast<int>(si);
    for (Column& col : cols_) {
      const double dc = node_weight(col, is);
      if (dc == 0.0) continue;
      activate(col);
      const double rel = dalpw_rel(is) * dc;  // d alpw / alpw
      col.du[is] = -u0[is] * rel;
      col.du[is + 1] = -u0[is + 1] * rel;
    }
  }

  void on_stage(int phase, int j, const StageMatrices& m, const cplx* u_in, const cplx* u_out) override {
    if (j == 0) std::copy(u_in, u_in + n_ + 1, hist_[0].begin());
    std::copy(u_out, u_out + n_ + 1, hist_[j + 1].begin());
    if (j + 1 < m.terms()) return;
    re_ = phase == 2 ? (s_.step_index() + 0.5) * s_.grid().dr_m : 0.0;
    std::size_t ir;
    double wr;
    detail::bracket(g_.ranges_m, re_, ir, wr);
    const int iz = s_.interface_index();
    todo_.clear();
    for (std::size_t c = 0; c < cols_.size(); ++c) {
      Column& col = cols_[c];
      col.wa = range_weight(col.a, ir, wr);
      col.plo = sup_lo_[col.b];
      col.phi = std::min(sup_hi_[col.b], iz);
      if (col.wa != 0.0 && col.plo <= col.phi)
        activate(col);
      else
        col.wa = 0.0;
      if (col.active) todo_.push_back(static_cast<int>(c));
    }
    const std::function<void(int)> job = [&](int t) {
      const std::size_t nt = static_cast<std::size_t>(team_.size());
      const std::size_t c0 = todo_.size() * t / nt, c1 = todo_.size() * (t + 1) / nt;
      Scratch& sc = scratch_[t];
      for (std::size_t c = c0; c < c1; c += kBlock) {
        const int k = static_cast<int>(std::min<std::size_t>(kBlock, c1 - c));
        cplx* du[kBlock];
        cplx* work[kBlock];
        const OperatorRow* dA[kBlock];
        int lo[kBlock], hi[kBlock];
        for (int b = 0; b < k; ++b) {
          Column& col = cols_[todo_[c + b]];
          du[b] = col.du.data();
          work[b] = sc.work[b].data();
          lo[b] = 0;
          hi[b] = -1;
          dA[b] = nullptr;
          if (col.wa != 0.0) {
            fill_row_derivatives(col, sc, sc.drow[b], lo[b], hi[b]);
            dA[b] = sc.drow[b].data();
          }
        }
        for (int jj = 0; jj < m.terms(); ++jj)
          m.apply_stage_tangent_block(jj, hist_[jj].data(), hist_[jj + 1].data(), k, du, work, dA, lo, hi);
      }
    };
    team_.run(job);
    last_ir_ = ir;
    last_wr_ = wr;
  }

  // Accumulates I and dI/dc at march range k (after start() or step()).
  void on_output(int k) {
    const double r = k * s_.grid().dr_m;
    const auto& cover = cover_[k];
    if (cover.empty()) return;
    const auto& u = s_.envelope();
    const auto& f3 = s_.point_coefficients().f3;
    for (int d = 0; d < nd_; ++d) {
      const double I = std::norm(s_.psi(recv_[d])) / r;
      for (const auto& [q, w] : cover) ir_(d + nd_ * q) += w * I;
    }
    if (sink_ != nullptr)
      for (const auto& qw : cover) open_slot(qw.first);
    const int iz = s_.interface_index();
    for (std::size_t c = 0; c < cols_.size(); ++c) {
      Column& col = cols_[c];
      if (!col.active) continue;
      const double wa = range_weight(col.a, last_ir_, last_wr_);
      for (int d = 0; d < nd_; ++d) {
        const DepthSampler& sm = recv_[d];
        cplx dpsi = 0.0;
        for (int p = 0; p < 2; ++p) {
          const int i = sm.i + p;
          const double wp = p == 0 ? 1.0 - sm.w : sm.w;
          if (wp == 0.0) continue;
          double df3 = 0.0;
          if (wa != 0.0 && i <= iz) df3 = f3[i] * dalpw_rel(i) * wa * depth_weight(col.b, i);
          dpsi += wp * (df3 * u[i] + f3[i] * col.du[i]);
        }
        di_[d] = 2.0 * std::real(std::conj(s_.psi(sm)) * dpsi) / r;
      }
      if (sink_ == nullptr) {
        for (const auto& [q, w] : cover)
          for (int d = 0; d < nd_; ++d) dir_(d + nd_ * q, static_cast<Eigen::Index>(c)) += w * di_[d];
      } else {
        for (const auto& [q, w] : cover) {
          Eigen::MatrixXd& D = slots_[slot_of_[q]];
          for (int d = 0; d < nd_; ++d) D(d, static_cast<Eigen::Index>(c)) += w * di_[d];
        }
      }
    }
    if (sink_ != nullptr)
      for (const auto& qw : cover)
        if (last_step_[qw.first] == k) emit(qw.first);
  }

  TlJacobian finish(int nq) {
    TlJacobian out;
    out.value_db.resize(nd_, nq);
    const double f = -10.0 / std::log(10.0);
    if (sink_ != nullptr) {
      // Ranges no march step reaches (I = 0) arrive last, with zero derivatives.
      for (int q = 0; q < nq; ++q)
        if (last_step_[q] < 0) {
          open_slot(q);
          emit(q);
        }
      for (Eigen::Index row = 0; row < ir_.size(); ++row)
        out.value_db(row % nd_, row / nd_) = -10.0 * std::log10(std::max(ir_(row), 1e-300));
      return out;
    }
    out.d_value_dc = dir_;
    for (Eigen::Index row = 0; row < ir_.size(); ++row) {
      const double I = std::max(ir_(row), 1e-300);
      out.value_db(row % nd_, row / nd_) = -10.0 * std::log10(I);
      out.d_value_dc.row(row) *= f / I;
    }
    return out;
  }

 private:
  static constexpr int kBlock = StageMatrices::kMaxTangentBlock;
  struct Column {
    int a = 0, b = 0;
    bool active = false;
    double wa = 0.0;        // range weight of the node at the current step
    int plo = 0, phi = -1;  // perturbed water points at the current step
    std::vector<cplx> du;
  };
  struct Scratch {
    std::vector<cplx> work[kBlock];
    std::vector<OperatorRow> drow[kBlock];
    std::vector<double> dalpw, dksq;
  };

  // Streaming: a zeroed nd x ncol block for range q (reused from closed ranges).
  void open_slot(int q) {
    if (slot_of_[q] >= 0) return;
    if (free_.empty()) {
      free_.push_back(static_cast<int>(slots_.size()));
      slots_.emplace_back();
    }
    const int s = free_.back();
    free_.pop_back();
    slots_[s].setZero(nd_, ncol_);
    slot_of_[q] = s;
  }
  // Range q is complete: the value and the scaling of finish(), to the sink, then the block is free.
  void emit(int q) {
    Eigen::MatrixXd& D = slots_[slot_of_[q]];
    const double f = -10.0 / std::log(10.0);
    Eigen::VectorXd v(nd_);
    for (int d = 0; d < nd_; ++d) {
      const double I = std::max(ir_(d + nd_ * q), 1e-300);
      v[d] = -10.0 * std::log10(I);
      D.row(d) *= f / I;
    }
    sink_->on_range(q, v, D);
    free_.push_back(slot_of_[q]);
    slot_of_[q] = -2;  // closed
  }

  void activate(Column& col) {
    if (col.active) return;
    col.active = true;
    col.du.assign(n_ + 1, 0.0);
  }

  static double range_weight(int a, std::size_t ir, double wr) {
    double w = 0.0;
    if (static_cast<std::size_t>(a) == ir) w += 1.0 - wr;
    if (static_cast<std::size_t>(a) == ir + 1) w += wr;
    return w;
  }
  double depth_weight(int b, int i) const {
    double w = 0.0;
    if (wz_idx_[i] == b) w += 1.0 - wz_w_[i];
    if (wz_idx_[i] + 1 == b) w += wz_w_[i];
    return w;
  }
  // d alpw / alpw per m/s at water point i: alpw = sqrt(c/c0).
  double dalpw_rel(int i) const { return 0.5 / s_.water_speed()[i]; }
  // δc at point i for the node of `col` at the current step.
  double node_weight(const Column& col, int i) const {
    std::size_t ir;
    double wr;
    detail::bracket(g_.ranges_m, 0.0, ir, wr);
    if (i > s_.interface_index()) return 0.0;
    return range_weight(col.a, ir, wr) * depth_weight(col.b, i);
  }

  // dA rows for δc_i = wa·W_b(z_i) at water points plo..phi (see tridiag.hpp for A).
  void fill_row_derivatives(const Column& col, Scratch& sc, std::vector<OperatorRow>& drow, int& rlo, int& rhi) const {
    const auto& pc = s_.point_coefficients();
    const auto& cw = s_.water_speed();
    const double w2 = s_.grid().omega * s_.grid().omega;
    const int n = n_, plo = col.plo, phi = col.phi;
    double* dalpw = sc.dalpw.data();
    double* dksq = sc.dksq.data();
    for (int i = plo; i <= phi; ++i) {
      const double dc = col.wa * depth_weight(col.b, i);
      dalpw[i] = pc.f3[i] * dalpw_rel(i) * dc;  // f3 = alpw in water
      dksq[i] = -2.0 * w2 / (cw[i] * cw[i] * cw[i]) * dc;
    }
    const double dz = s_.grid().dz_m;
    const double cfact = 0.5 / (dz * dz);
    constexpr double dfact = 1.0 / 12.0;
    rlo = std::max(2, plo - 1);
    rhi = std::min(n - 1, phi + 1);
    const auto& f1 = pc.f1;
    const auto& f2 = pc.f2;
    const auto& f3 = pc.f3;
    auto df1 = [&](int i) { return (i >= plo && i <= phi) ? -dalpw[i] / (f3[i] * f3[i]) : 0.0; };
    auto df3 = [&](int i) { return (i >= plo && i <= phi) ? dalpw[i] : 0.0; };
    auto dk = [&](int i) { return (i >= plo && i <= phi) ? dksq[i] : 0.0; };
    for (int i = rlo; i <= rhi; ++i) {
      const double dc1 = cfact * (f2[i - 1] + f2[i]) * (df1(i) * f3[i - 1] + f1[i] * df3(i - 1));
      const double dc2 = -cfact * (f2[i - 1] + 2.0 * f2[i] + f2[i + 1]) * (df1(i) * f3[i] + f1[i] * df3(i));
      const double dc3 = cfact * (f2[i] + f2[i + 1]) * (df1(i) * f3[i + 1] + f1[i] * df3(i + 1));
      OperatorRow& r = drow[i - rlo];
      r.d1 = dc1 + dfact * (dk(i - 1) + dk(i));
      r.d2 = dc2 + dfact * (dk(i - 1) + 6.0 * dk(i) + dk(i + 1));
      r.d3 = dc3 + dfact * (dk(i) + dk(i + 1));
    }
  }

  Solver& s_;
  const SoundSpeedGrid& g_;
  int n_, nd_;
  std::vector<int> wz_idx_, sup_lo_, sup_hi_;
  Team team_;
  std::vector<double> wz_w_, di_;
  std::vector<Column> cols_;
  std::vector<int> todo_;
  std::vector<Scratch> scratch_;
  std::vector<std::vector<cplx>> hist_;
  std::vector<DepthSampler> recv_;
  std::vector<std::vector<std::pair<int, double>>> cover_;
  Eigen::VectorXd ir_;
  Eigen::MatrixXd dir_;
  TangentRowSink* sink_;
  std::vector<int> last_step_;  // last march step of each receiver range's window (-1: none)
  std::vector<int> slot_of_, free_;
  std::vector<Eigen::MatrixXd> slots_;
  int ncol_ = 0;
  double re_ = 0.0, last_wr_ = 0.0;
  std::size_t last_ir_ = 0;
};

}  // namespace

TlJacobian tl_jacobian(const Problem& problem, const OutputRequest& request, const TangentOptions& options) {
  if (options.threads < 1)
    throw std::invalid_argument("TangentOptions.threads = " + std::to_string(options.threads) + ": expected >= 1");
  const auto* g = std::get_if<SoundSpeedGrid>(&problem.environment.water_field);
  if (g == nullptr) throw std::invalid_argument("tl_jacobian: Environment.water_field must hold a SoundSpeedGrid (the SVP grid)");
  Solver solver(problem);
  const auto& grid = std::get<SoundSpeedGrid>(solver.problem().environment.water_field);
  TangentMarch tm(solver, grid, request, options.threads, options.sink);
  solver.set_observer(&tm);
  solver.start();
  tm.on_output(1);
  while (!solver.done()) {
    solver.step();
    tm.on_output(solver.step_index());
  }
  solver.set_observer(nullptr);
  return tm.finish(static_cast<int>(request.receiver_ranges_m.size()));
}

}  // namespace areabench::pe
