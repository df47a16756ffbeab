#include "areabench/solvers/bnb_bound.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "areabench/errors.hpp"
#include "areabench/limits.hpp"
#include "areabench/parallel.hpp"
#include "areabench/solvers/greedy.hpp"

namespace areabench::solvers {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
using Block = std::vector<std::pair<int, double>>;  // (index into the window's node set, count)

// Incremental block Cholesky of a fixed covariance S (nodes of one window, conditioned on the data
// outside it) plus the data noise Rω/count: push(b) returns the increase of ||L⁻¹ H||²_F, the
// weighted reduction of the column's targets (H = the conditional target-data covariances, scaled
// by √w). The same recursion as oa::IncrementalOa, on a precomputed covariance.
class ConditionalOa {
 public:
  ConditionalOa(const Eigen::MatrixXd& S, const Eigen::MatrixXd& H, double noise, int cap)
      : S_(S), H_(H), noise_(noise), L_(cap, cap), Y_(cap, H.cols()), W_(cap, cap), T_(cap, H.cols()) {}

  double push(const Block& b) {
    const int ma = m_, mb = static_cast<int>(b.size()), q = static_cast<int>(H_.cols());
    marks_.push_back(ma);
    if (mb == 0) return 0.0;
    if (ma + mb > L_.rows()) throw std::logic_error("window bound: data beyond the reserved capacity");
    auto W = W_.topLeftCorner(ma, mb);  // L11⁻¹ K_ab = L21ᵀ
    for (int j = 0; j < mb; ++j)
      for (int i = 0; i < ma; ++i) W(i, j) = S_(idx_[i], b[j].first);
    if (ma > 0) L_.topLeftCorner(ma, ma).triangularView<Eigen::Lower>().solveInPlace(W);
    auto L22 = L_.block(ma, ma, mb, mb);
    for (int j = 0; j < mb; ++j)
      for (int i = 0; i < mb; ++i) L22(i, j) = S_(b[i].first, b[j].first);
    for (int i = 0; i < mb; ++i) L22(i, i) += noise_ / b[i].second;
    if (ma > 0) L22.noalias() -= W.transpose() * W;
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(L22);
    if (llt.info() != Eigen::Success) {
      marks_.pop_back();
      throw NotPositiveDefinite("window bound: conditional Cov(d', d') (Eq. 5.15) is not positive definite");
    }
    if (ma > 0) L_.block(ma, 0, mb, ma) = W.transpose();
    auto Hb = T_.topRows(mb);
    for (int i = 0; i < mb; ++i) Hb.row(i) = H_.row(b[i].first);
    if (ma > 0) Hb.noalias() -= W.transpose() * Y_.topRows(ma);
    L22.triangularView<Eigen::Lower>().solveInPlace(Hb);
    Y_.middleRows(ma, mb) = Hb;
    for (int i = 0; i < mb; ++i) idx_.push_back(b[i].first);
    m_ = ma + mb;
    (void)q;
    return Hb.squaredNorm();
  }
  void pop() {
    m_ = marks_.back();
    marks_.pop_back();
    idx_.resize(m_);
  }

 private:
  const Eigen::MatrixXd& S_;
  const Eigen::MatrixXd& H_;
  double noise_;
  Eigen::MatrixXd L_, Y_, W_, T_;
  std::vector<int> idx_, marks_;
  int m_ = 0;
};

// Samples of one live arc u -> v of stage k.
struct Arc {
  int u, v;
  oa::DataSet d;
};
using StageArcs = std::vector<std::vector<Arc>>;  // per stage k: its arcs
using NodeCounts = std::vector<std::pair<int, double>>;  // (OA grid node, count)

// A node on some start-end path (the graph keeps only nodes reachable from the start).
struct Live {
  const PathGraph& g;
  std::vector<char> reaches;
  bool operator()(int v) const { return v != g.end() && reaches[v]; }
};

StageArcs live_arcs(const PathGraph& g, const oa::OaModel& M, const Live& live) {
  const int N = g.stages();
  const double h = M.instance().auv.sample_spacing_m();
  StageArcs arcs(N);
  for (int k = 0; k < N; ++k)
    for (int u : g.stage_nodes(k))
      if (live(u))
        for (int v : g.successors(u))
          if (live(v)) {
            Arc a{u, v, {}};
            oa::project_segment(M.grid(), g.stage_range(k), g.nodes()[u].depth_m, g.stage_range(k + 1), g.nodes()[v].depth_m, h,
                                k == N - 1, a.d);
            arcs[k].push_back(std::move(a));
          }
  return arcs;
}

// Window of a column with the stage kc nearest its range: segments kc-before .. kc+after-1,
// clipped to the path of N segments, at least one segment.
std::pair<int, int> window_of(int kc, int before, int after, int N) {
  std::pair<int, int> w{std::max(0, kc - before), std::min(N, kc + after)};
  if (w.first == w.second) (w.second < N ? w.second : w.first) += w.second < N ? 1 : -1;
  return w;
}

// Per stage: the largest count any arc of the stage puts on each node (in first-hit order).
std::vector<NodeCounts> stage_maxima(const StageArcs& arcs, int grid_size) {
  std::vector<NodeCounts> smax(arcs.size());
  std::vector<double> mx(grid_size, 0.0);
  for (size_t k = 0; k < arcs.size(); ++k) {
    std::vector<int> touched;
    for (const Arc& a : arcs[k])
      for (const oa::Datum& d : a.d) {
        if (mx[d.node] == 0) touched.push_back(d.node);
        mx[d.node] = std::max(mx[d.node], d.count);
      }
    for (int x : touched) smax[k].push_back({x, mx[x]}), mx[x] = 0;
  }
  return smax;
}

// Dominating data of the stages outside [lo, hi) (lo = hi: of every stage): the stage shares
// summed per node in stage order, nodes in index order.
oa::DataSet dominating(const std::vector<NodeCounts>& smax, int grid_size, int lo, int hi) {
  std::vector<double> cnt(grid_size, 0.0);
  std::vector<int> touched;
  for (int k = 0; k < static_cast<int>(smax.size()); ++k) {
    if (k >= lo && k < hi) continue;
    for (const auto& [x, c] : smax[k]) {
      if (cnt[x] == 0) touched.push_back(x);
      cnt[x] += c;
    }
  }
  std::sort(touched.begin(), touched.end());
  oa::DataSet D;
  D.reserve(touched.size());
  for (int x : touched) D.push_back({x, cnt[x]});
  return D;
}

// Nodes the arcs of segments lo..hi-1 can sample, in first-hit order; xi[node] = its index or -1.
std::vector<int> window_nodes(const StageArcs& arcs, int lo, int hi, std::vector<int>& xi) {
  std::vector<int> X;
  for (int k = lo; k < hi; ++k)
    for (const Arc& a : arcs[k])
      for (const oa::Datum& d : a.d)
        if (xi[d.node] < 0) xi[d.node] = static_cast<int>(X.size()), X.push_back(d.node);
  return X;
}

// Conditioning cost of a column (flops, bytes): one Cholesky of its `no` dominating data, solves
// for the window's `nx` nodes and `q` targets, the window's incremental factor.
std::pair<double, double> conditioning_cost(int no, int nx, int q) {
  const double dno = no, dnx = nx, dq = q;
  return {dno * dno * dno / 3 + dno * dno * (dnx + dq) + dno * (dnx + dq) * (dnx + dq),
          8.0 * (dno * dno + dno * (dnx + dq) + dnx * dnx + 4 * dnx * (dnx + dq))};
}

// One column's covariances given the dominating data O outside its window: S = Cov(window nodes),
// H = √w-scaled Cov(window nodes, targets), both conditioned on O, and base = the reduction O
// alone gives the targets (||Zt||²).
struct Conditioned {
  Eigen::MatrixXd S, H;
  double base = 0;
};
Conditioned condition_column(const oa::OaModel& M, const Eigen::VectorXd& sw, const std::vector<int>& X,
                             const std::vector<int>& tg, const oa::DataSet& O) {
  const int nx = static_cast<int>(X.size()), no = static_cast<int>(O.size()), q = static_cast<int>(tg.size());
  auto sig = [&](int a, int b) { return M.node_sigma(a) * M.node_sigma(b) * M.rho_nodes(a, b); };
  auto tcov = [&](int t, int node) { return sw[t] * M.sigma()[t] * M.node_sigma(node) * M.rho_svp_node(t, node); };
  Conditioned C{Eigen::MatrixXd(nx, nx), Eigen::MatrixXd(nx, q), 0.0};
  for (int j = 0; j < nx; ++j)
    for (int i = 0; i < nx; ++i) C.S(i, j) = sig(X[i], X[j]);
  for (int t = 0; t < q; ++t)
    for (int i = 0; i < nx; ++i) C.H(i, t) = tcov(tg[t], X[i]);
  if (no == 0) return C;
  // Condition the window's nodes and the targets on O: S -= ZXᵀZX, H -= ZXᵀZt, base = ||Zt||².
  Eigen::MatrixXd K(no, no), Z(no, nx + q);
  for (int j = 0; j < no; ++j)
    for (int i = 0; i < no; ++i) K(i, j) = sig(O[i].node, O[j].node);
  for (int i = 0; i < no; ++i) K(i, i) += M.noise_variance(O[i]);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(K);
  if (llt.info() != Eigen::Success)
    throw NotPositiveDefinite("window bound: Cov(d', d') (Eq. 5.15) of the dominating data is not positive definite");
  for (int j = 0; j < nx; ++j)
    for (int i = 0; i < no; ++i) Z(i, j) = sig(O[i].node, X[j]);
  for (int t = 0; t < q; ++t)
    for (int i = 0; i < no; ++i) Z(i, nx + t) = tcov(tg[t], O[i].node);
  K.triangularView<Eigen::Lower>().solveInPlace(Z);
  const auto ZX = Z.leftCols(nx);
  const auto Zt = Z.rightCols(q);
  C.base = Zt.squaredNorm();
  C.S.noalias() -= ZX.transpose() * ZX;
  C.H.noalias() -= ZX.transpose() * Zt;
  return C;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

WindowBound::WindowBound(const PathGraph& g, const oa::OaModel& M, const WindowBoundOptions& o) : g_(g) {
  if (o.before < 0 || o.after < 0 || o.before + o.after < 1)
    throw std::invalid_argument("window bound: before and after must be >= 0 with before + after >= 1");
  N_ = g.stages();
  pos_.assign(g.node_count(), -1);
  width_.assign(N_ + 1, 0);
  for (int k = 0; k <= N_; ++k) {
    const auto& s = g.stage_nodes(k);
    width_[k] = static_cast<int>(s.size());
    for (int i = 0; i < width_[k]; ++i) pos_[s[i]] = i;
  }
  const Live live{g, reaches_last_stage(g)};
  const StageArcs arcs = live_arcs(g, M, live);
  const std::vector<std::vector<int>> targets = plan_columns(M, o);
  const std::vector<NodeCounts> smax = stage_maxima(arcs, M.grid().size());
  const int grid_size = M.grid().size();
  const Eigen::VectorXd sw = M.weights().cwiseSqrt();
  const double noise = M.instance().svp.noise_variance;
  std::vector<long long> evaluated(cols_.size(), 0);
  std::vector<char> done(cols_.size(), 0), prior(cols_.size(), 0), monotone(cols_.size(), 0);
  std::vector<double> column_bytes(cols_.size(), 0.0);
  auto stopped = [&] { return o.stop && o.stop(); };
  const double mem_bytes = limits().max_memory_mb * 1024.0 * 1024.0;
  // Which columns are tabled: each must fit the memory limit (with `threads` columns at once);
  // under a time limit, a column starts only while the tables' elapsed time plus its predicted
  // time fits table_time_fraction of the time left at the start, so on a long section the set-up
  // stays within the budget. The prediction: its conditioning's flops at the rate measured on the
  // columns done so far (1e10 flops/s before the first) plus its tuples at the measured time per
  // tuple (30 µs before the first). The others are bounded by R_c(U) below.
  std::vector<double> flops_of(cols_.size(), 0.0);
  for (size_t ci = 0; ci < cols_.size(); ++ci) {
    std::vector<int> xi(grid_size, -1);
    const int nx = static_cast<int>(window_nodes(arcs, cols_[ci].lo, cols_[ci].hi, xi).size());
    const auto [flops, bytes] = conditioning_cost(static_cast<int>(dominating(smax, grid_size, cols_[ci].lo, cols_[ci].hi).size()), nx,
                                                  static_cast<int>(targets[ci].size()));
    flops_of[ci] = flops;
    column_bytes[ci] = bytes;
    if (!(bytes * std::max(1, o.threads) <= mem_bytes)) monotone[ci] = 1;
  }
  const auto t_tables = std::chrono::steady_clock::now();
  const double table_s =
      o.table_time_fraction * (o.seconds_left ? std::max(0.0, o.seconds_left()) : std::numeric_limits<double>::infinity());
  std::mutex rate_mu;
  double flops_rate = 1e10, tuple_s = 30e-6;
  parallel_jobs(
      static_cast<int>(cols_.size()), std::max(1, o.threads), [] { return 0; },
      [&](int&, int ci) {
        if (stopped() || monotone[ci]) return;
        if (std::isfinite(table_s)) {
          std::lock_guard<std::mutex> lock(rate_mu);
          const double predicted = flops_of[ci] / flops_rate + static_cast<double>(cols_[ci].table.size()) * tuple_s;
          if (seconds_since(t_tables) + predicted > table_s) {
            monotone[ci] = 1;
            return;
          }
        }
        const auto t_column = std::chrono::steady_clock::now();
        Column& c = cols_[ci];
        std::vector<int> xi(grid_size, -1);
        const std::vector<int> X = window_nodes(arcs, c.lo, c.hi, xi);
        const oa::DataSet O = dominating(smax, grid_size, c.lo, c.hi);
        const Conditioned C = condition_column(M, sw, X, targets[ci], O);
        if (!O.empty()) {
          std::lock_guard<std::mutex> lock(rate_mu);
          flops_rate = flops_of[ci] / std::max(seconds_since(t_column), 1e-6);
        }
        const auto t_tuples = std::chrono::steady_clock::now();
        // Every window tuple, depth first, on one incremental factorization.
        std::vector<std::vector<std::pair<int, Block>>> out(g.node_count());  // arc blocks by tail node
        int cap = 0;
        for (int k = c.lo; k < c.hi; ++k) {
          int widest = 0;
          for (const Arc& a : arcs[k]) {
            Block b;
            for (const oa::Datum& d : a.d) b.push_back({xi[d.node], d.count});
            widest = std::max(widest, static_cast<int>(b.size()));
            out[a.u].push_back({a.v, std::move(b)});
          }
          cap += widest;
        }
        ConditionalOa ev(C.S, C.H, noise, std::max(cap, 1));
        long long idx = 0, n = 0;
        bool halted = false;
        auto dfs = [&](auto&& self, int u, int j, double acc) -> void {
          if (halted) return;
          idx += pos_[u] * c.stride[j - c.lo];
          if (j == c.hi) {
            c.table[idx] = C.base + acc;
            if (++n % 256 == 0 && stopped()) halted = true;
          } else {
            for (const auto& [v, b] : out[u]) {
              const double inc = ev.push(b);
              self(self, v, j + 1, acc + inc);
              ev.pop();
            }
          }
          idx -= pos_[u] * c.stride[j - c.lo];
        };
        for (int u : g.stage_nodes(c.lo))
          if (live(u)) dfs(dfs, u, c.lo, 0.0);
        evaluated[ci] = n;
        done[ci] = !halted;
        if (n > 0) {
          std::lock_guard<std::mutex> lock(rate_mu);
          tuple_s = seconds_since(t_tuples) / static_cast<double>(n);
        }
      });
  for (long long n : evaluated) windows_ += n;
  for (double b : column_bytes) column_bytes_ = std::max(column_bytes_, b);
  incomplete_ = static_cast<int>(std::count(done.begin(), done.end(), 0)) - static_cast<int>(std::count(monotone.begin(), monotone.end(), 1));
  monotone_ = static_cast<int>(std::count(monotone.begin(), monotone.end(), 1));
  if (incomplete_ + monotone_ > 0) {
    // Every column without a table (stopped, or its conditioning does not fit): R_c(U), U = every
    // stage's dominating data, >= T_c of every window tuple (monotonicity). It is computed by the
    // banded OA (objectives/oa/src/banded_oa.cpp, time and memory linear in the section) for the
    // targets of those columns only, plus its stated error bound, so it stays an upper bound. The
    // prior variance when the time is up or the banded OA fails.
    const oa::DataSet U = dominating(smax, grid_size, 0, 0);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(M.size());
    for (size_t ci = 0; ci < cols_.size(); ++ci)
      if (!done[ci])
        for (int t : targets[ci]) b[t] = sw[t];
    Eigen::VectorXd ur;
    oa::BandedOaStats st;
    bool exact = !(o.seconds_left && o.seconds_left() <= 0);
    if (exact) {
      try {
        M.banded_reduction(U, b, &ur, &st);
      } catch (const NotPositiveDefinite&) {
        exact = false;
      } catch (const std::bad_alloc&) {
        exact = false;
      }
    }
    for (size_t ci = 0; ci < cols_.size(); ++ci) {
      if (done[ci]) continue;
      // The stated error is relative to the sum over these columns, and every path's bound
      // holds each column once: raising each term by that fraction of itself covers it. The
      // prior variance Σ w σ² when the banded OA could not run.
      double r = 0;
      if (exact) {
        for (int t : targets[ci]) r += M.weights()[t] * ur[t];
        r *= 1 + st.error_bound;
      } else {
        for (int t : targets[ci]) r += M.weights()[t] * M.sigma()[t] * M.sigma()[t];
        prior[ci] = 1;
      }
      std::fill(cols_[ci].table.begin(), cols_[ci].table.end(), r);
    }
  }
  prior_ = static_cast<int>(std::count(prior.begin(), prior.end(), 1));
  solve_dp(live.reaches);
}

// Columns: the SVP points of one range of the SVP grid, windowed around the nearest stage; the
// windows narrowed (the longer side first) until the tables fit max_tuples. Returns each column's
// SVP points (targets).
std::vector<std::vector<int>> WindowBound::plan_columns(const oa::OaModel& M, const WindowBoundOptions& o) {
  std::map<int, std::vector<int>> by_range;
  const int nz_svp = M.instance().svp.sigma_m_s.z.size();
  for (int i = 0; i < M.size(); ++i) by_range[M.svp_grid_index(i) / nz_svp].push_back(i);
  std::vector<int> centre;
  for (auto& [ir, pts] : by_range)
    centre.push_back(std::clamp(static_cast<int>(std::lround(M.svp_range(pts[0]) / g_.stage_spacing())), 0, N_));
  before_ = o.before;
  after_ = o.after;
  auto tuples = [&] {
    double t = 0;
    for (int kc : centre) {
      const auto [lo, hi] = window_of(kc, before_, after_, N_);
      double size = 1;
      for (int j = lo; j <= hi; ++j) size *= width_[j];
      t += size;
    }
    return t;
  };
  while (before_ + after_ > 1 && tuples() > static_cast<double>(o.max_tuples)) (before_ > after_ ? before_ : after_) -= 1;
  std::vector<std::vector<int>> targets;
  int ci0 = 0;
  for (auto& [ir, pts] : by_range) {
    Column c;
    std::tie(c.lo, c.hi) = window_of(centre[ci0++], before_, after_, N_);
    c.stride.assign(c.hi - c.lo + 1, 0);
    long long size = 1;
    for (int j = c.hi; j >= c.lo; --j) {
      c.stride[j - c.lo] = size;
      size *= width_[j];
    }
    c.table.assign(size, kNegInf);
    L_ = std::max(L_, c.hi - c.lo);
    cols_.push_back(std::move(c));
    targets.push_back(pts);
  }
  return targets;
}

// Backward DP over states (the last L waypoints): V_[k][state] = the best sum of the terms still
// open after the state's waypoints over every completion; `reaches` marks the live nodes.
void WindowBound::solve_dp(const std::vector<char>& reaches) {
  auto live = [&](int v) { return v != g_.end() && reaches[v]; };
  ending_.assign(N_ + 1, {});
  for (int ci = 0; ci < columns(); ++ci) ending_[cols_[ci].hi].push_back(ci);
  sstride_.assign(N_ + 1, {});
  V_.assign(N_ + 1, {});
  for (int k = 0; k <= N_; ++k) {
    const int first = std::max(0, k - L_ + 1);
    sstride_[k].assign(k - first + 1, 0);
    long long size = 1;
    for (int j = k; j >= first; --j) {
      sstride_[k][j - first] = size;
      size *= width_[j];
    }
    V_[k].assign(size, kNegInf);
  }
  std::fill(V_[N_].begin(), V_[N_].end(), 0.0);
  std::vector<int> nodes(N_ + 1, g_.start());
  for (int k = N_ - 1; k >= 0; --k) {
    const int first = std::max(0, k - L_ + 1);
    for (long long s = 0; s < static_cast<long long>(V_[k].size()); ++s) {
      long long rest = s;
      for (int j = first; j <= k; ++j) {
        const long long st = sstride_[k][j - first];
        nodes[j] = g_.stage_nodes(j)[rest / st];
        rest %= st;
      }
      const int u = nodes[k];
      if (!live(u)) continue;
      double best = kNegInf;
      for (int v : g_.successors(u)) {
        if (!live(v)) continue;
        nodes[k + 1] = v;
        const double tail = V_[k + 1][state_index(k + 1, nodes)];
        if (tail == kNegInf) continue;
        const double here = step(nodes, k + 1);
        if (here == kNegInf) continue;
        best = std::max(best, here + tail);
      }
      V_[k][s] = best;
    }
  }
}

long long WindowBound::tuple_index(const Column& c, const std::vector<int>& nodes) const {
  long long idx = 0;
  for (int j = c.lo; j <= c.hi; ++j) idx += pos_[nodes[j]] * c.stride[j - c.lo];
  return idx;
}

long long WindowBound::state_index(int k, const std::vector<int>& nodes) const {
  const int first = std::max(0, k - L_ + 1);
  long long idx = 0;
  for (int j = first; j <= k; ++j) idx += pos_[nodes[j]] * sstride_[k][j - first];
  return idx;
}

double WindowBound::step(const std::vector<int>& nodes, int k) const {
  double s = 0;
  for (int ci : ending_[k]) s += cols_[ci].table[tuple_index(cols_[ci], nodes)];
  return s;
}

double WindowBound::completion(const std::vector<int>& nodes, int k) const { return V_[k][state_index(k, nodes)]; }

double WindowBound::path_bound(const std::vector<int>& nodes) const {
  double s = 0;
  for (int k = 1; k <= N_; ++k) s += step(nodes, k);
  return s;
}

double WindowBound::root() const { return V_[0][0]; }

double WindowBound::table_bytes() const {
  double b = 0;
  for (const Column& c : cols_) b += 8.0 * static_cast<double>(c.table.size());
  for (const auto& v : V_) b += 8.0 * static_cast<double>(v.size());
  return b;
}

}  // namespace areabench::solvers
