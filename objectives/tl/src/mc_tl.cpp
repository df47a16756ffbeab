#include "areabench/tl/mc_tl.hpp"

#include "areabench/limits.hpp"

#include "areabench/random.hpp"
#include "areabench/distribute.hpp"
#include "areabench/parallel.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "areabench/registry.hpp"
#include "areabench/tl/linear_tl.hpp"
#include "areabench/oa/correlation.hpp"

namespace areabench::tl {

namespace {

// Sorted union of two increasing coordinate lists, merging values closer than 1e-9 m.
std::vector<double> merge_axes(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> u(a);
  u.insert(u.end(), b.begin(), b.end());
  std::sort(u.begin(), u.end());
  std::vector<double> out;
  for (double v : u)
    if (out.empty() || v - out.back() > 1e-9) out.push_back(v);
  return out;
}

int index_of(const std::vector<double>& axis, double v) {
  const auto it = std::lower_bound(axis.begin(), axis.end(), v - 1e-9);
  return static_cast<int>(it - axis.begin());
}

// Stream for (seed, truth, realization, purpose): purpose 0 = truth, 1 = realization.
std::mt19937_64 stream(std::uint64_t seed, int truth, int realization, int purpose) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ static_cast<std::uint64_t>(truth + 1));
  h = splitmix64(h ^ (static_cast<std::uint64_t>(realization + 1) << 20));
  h = splitmix64(h ^ static_cast<std::uint64_t>(purpose + 7));
  std::seed_seq seq{static_cast<std::uint32_t>(h), static_cast<std::uint32_t>(h >> 32)};
  return std::mt19937_64(seq);
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Weighted sum of per-point sample variances of rows 0..count-1 of S (count x q).
double weighted_variance(const Eigen::MatrixXd& S, const Eigen::VectorXd& w, int count) {
  const auto top = S.topRows(count);
  const Eigen::RowVectorXd mean = top.colwise().mean();
  const Eigen::RowVectorXd var = (top.rowwise() - mean).colwise().squaredNorm() / (count - 1);
  return var.dot(w.transpose());
}

// OA gain K = Cov(c1,d') Cov(d',d')⁻¹ (n x m, step 4) and the datum noise sd sqrt(Rω/N_i), m/s.
void oa_gain(const oa::OaModel& M, const oa::DataSet& d, Eigen::MatrixXd& K, Eigen::VectorXd& noise_sd) {
  Eigen::MatrixXd Kd = M.data_cov(d);
  oa::checked_cholesky(Kd, "Cov(d', d') (Eq. 5.15)");
  K = M.cross_cov(d).transpose();
  auto L = Kd.triangularView<Eigen::Lower>();
  L.solveInPlace(K);
  L.transpose().solveInPlace(K);
  K.transposeInPlace();
  noise_sd.resize(static_cast<Eigen::Index>(d.size()));
  for (std::size_t a = 0; a < d.size(); ++a) noise_sd[static_cast<Eigen::Index>(a)] = std::sqrt(M.noise_variance(d[a]));
}

}  // namespace

Eigen::MatrixXd gaussian_corr_sqrt(const std::vector<double>& x, double L) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd R(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) R(i, j) = oa::prior_correlation_1d(x[i] - x[j], L);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(R);
  const Eigen::VectorXd s = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * s.asDiagonal() * es.eigenvectors().transpose();
}

Eigen::MatrixXd gaussian_corr_factor(const std::vector<double>& x, double L, double rel_tol) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd R(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) R(i, j) = oa::prior_correlation_1d(x[i] - x[j], L);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(R);  // eigenvalues ascending
  const Eigen::VectorXd& lam = es.eigenvalues();
  const double cut = rel_tol * lam[n - 1];
  int k = 0;
  while (k < n && lam[n - 1 - k] > cut) ++k;
  k = std::max(k, 1);
  return es.eigenvectors().rightCols(k) * lam.tail(k).cwiseSqrt().asDiagonal();
}

PriorSampler::PriorSampler(const oa::OaModel& model) : model_(model) {
  const Instance& inst = model.instance();
  const oa::OaGrid& g = model.grid();
  std::vector<double> oa_r(g.nr()), oa_z(g.nz());
  for (int i = 0; i < g.nr(); ++i) oa_r[i] = i * g.dr();
  for (int j = 0; j < g.nz(); ++j) oa_z[j] = j * g.dz();
  const std::vector<double> ur = merge_axes(inst.svp.sigma_m_s.r.x, oa_r);
  const std::vector<double> uz = merge_axes(inst.svp.sigma_m_s.z.x, oa_z);
  Sr_ = gaussian_corr_sqrt(ur, inst.svp.Lr_m);
  Sz_ = gaussian_corr_sqrt(uz, inst.svp.Lz_m);
  for (int i = 0; i < model.size(); ++i) {
    svp_r_.push_back(index_of(ur, model.svp_range(i)));
    svp_z_.push_back(index_of(uz, model.svp_depth(i)));
  }
  for (double r : oa_r) oa_r_.push_back(index_of(ur, r));
  for (double z : oa_z) oa_z_.push_back(index_of(uz, z));
}

void PriorSampler::sample(std::mt19937_64& rng, Eigen::MatrixXd& X) const {
  Eigen::MatrixXd Z, SZ;
  sample(rng, X, Z, SZ);
}

void PriorSampler::sample(std::mt19937_64& rng, Eigen::MatrixXd& X, Eigen::MatrixXd& Z, Eigen::MatrixXd& SZ) const {
  std::normal_distribution<double> nd;
  Z.resize(Sr_.rows(), Sz_.rows());
  for (Eigen::Index j = 0; j < Z.cols(); ++j)
    for (Eigen::Index i = 0; i < Z.rows(); ++i) Z(i, j) = nd(rng);
  // Sr Z Sz': the same two products Eigen forms for the nested expression (tests: bit-identical).
  SZ.noalias() = Sr_ * Z;
  X.noalias() = SZ * Sz_.transpose();
}

double PriorSampler::node(const Eigen::MatrixXd& X, int node) const {
  const oa::OaGrid& g = model_.grid();
  return model_.node_sigma(node) * X(oa_r_[g.ir(node)], oa_z_[g.iz(node)]);
}

McEstimate mc_estimate(const McResult& r, const Eigen::VectorXd& w, int count) {
  McEstimate e;
  const int T = static_cast<int>(r.samples.size());
  if (T == 0) throw std::invalid_argument("mc_estimate: the result kept no samples (keep_samples = false)");
  count = std::min<int>(count, static_cast<int>(r.samples[0].rows()));
  if (count < 2) throw std::invalid_argument("mc_estimate: expected at least 2 realizations");
  e.realizations = count;
  std::vector<double> v(T);
  for (int t = 0; t < T; ++t) v[t] = weighted_variance(r.samples[t], w, count);
  double mean = 0;
  for (double x : v) mean += x;
  mean /= T;
  e.value = mean;
  if (T >= 2) {
    double ss = 0;
    for (double x : v) ss += (x - mean) * (x - mean);
    e.std_error = std::sqrt(ss / (T - 1) / T);
  } else {
    // Jackknife over realizations (leave one out) of the single truth.
    const auto S = r.samples[0].topRows(count);
    const Eigen::RowVectorXd s1 = S.colwise().sum(), s2 = S.cwiseAbs2().colwise().sum();
    std::vector<double> loo(count);
    double lm = 0;
    const int m = count - 1;
    Eigen::RowVectorXd a(S.cols()), b(S.cols()), var(S.cols());  // reused: no allocation per k
    for (int k = 0; k < count; ++k) {
      a = s1 - S.row(k);
      b = s2 - S.row(k).cwiseAbs2();
      var = ((b - a.cwiseAbs2() / m) / (m - 1)).cwiseMax(0.0);
      loo[k] = m >= 2 ? var.dot(w.transpose()) : 0.0;
      lm += loo[k];
    }
    lm /= count;
    double ss = 0;
    for (double x : loo) ss += (x - lm) * (x - lm);
    e.std_error = std::sqrt(ss * (count - 1) / count);
  }
  return e;
}

// One thread's PE workspace. Between calls c keeps the set-up's values c̄ at the grid entries
// that are no SVP point (run() overwrites exactly the SVP entries in every realization).
struct McWorker {
  pe::Solver solver;
  pe::Result res;
  TlField field;
  std::vector<double> c;
  McScratch scratch;
  Eigen::VectorXd ck;
};

struct MonteCarloTl::WorkerPool {
  std::mutex mutex;
  std::vector<std::unique_ptr<McWorker>> idle;
};

namespace {
// A worker leased from the pool for one thread of run(); returned when the thread is done.
class WorkerLease {
 public:
  WorkerLease(std::mutex& m, std::vector<std::unique_ptr<McWorker>>& idle, const PeSetup& setup) : mutex_(m), idle_(idle) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!idle_.empty()) {
        w_ = std::move(idle_.back());
        idle_.pop_back();
      }
    }
    if (!w_) {
      const auto& g0 = std::get<pe::SoundSpeedGrid>(setup.problem.environment.water_field);
      w_ = std::make_unique<McWorker>(McWorker{pe::Solver(setup.problem), pe::Result{}, TlField{}, g0.c_mps, {}, {}});
    }
  }
  WorkerLease(WorkerLease&&) = delete;
  ~WorkerLease() {
    std::lock_guard<std::mutex> lock(mutex_);
    idle_.push_back(std::move(w_));
  }
  McWorker& operator*() const { return *w_; }

 private:
  std::mutex& mutex_;
  std::vector<std::unique_ptr<McWorker>>& idle_;
  std::unique_ptr<McWorker> w_;
};
}  // namespace

MonteCarloTl::MonteCarloTl(const Instance& inst, McOptions opt)
    : inst_(std::make_shared<const Instance>(inst)),
      model_(std::make_shared<const oa::OaModel>(*inst_)),
      setup_(make_pe_setup(*inst_)),
      sampler_(*model_),
      opt_(opt),
      workers_(std::make_shared<WorkerPool>()) {
  if (opt_.truths < 1) throw std::invalid_argument("mc_tl: truths = " + std::to_string(opt_.truths) + ": expected >= 1");
  if (opt_.realizations < 2)
    throw std::invalid_argument("mc_tl: realizations = " + std::to_string(opt_.realizations) + ": expected >= 2");
}

McResult MonteCarloTl::posterior(const std::vector<double>& depths_m, Field field, bool keep) const {
  return run(prepare(&depths_m, opt_.truths, opt_.unresolved), opt_.realizations, field, keep, nullptr, nullptr);
}

McResult MonteCarloTl::prior(int realizations, Field field, bool keep, Eigen::VectorXd* tl_map,
                             Eigen::VectorXd* tlr_map) const {
  if (realizations < 2) throw std::invalid_argument("mc_tl prior: expected at least 2 realizations");
  return run(prepare(nullptr, 1, false), realizations, field, keep, tl_map, tlr_map);
}

McPrepared MonteCarloTl::prepare(const std::vector<double>* depths, int T, bool unresolved) const {
  const oa::OaModel& M = *model_;
  McPrepared p;
  p.unresolved_sd = unresolved ? std::sqrt(inst_->svp.unresolved_variance) : 0.0;
  p.cplus.assign(T, M.prior_mean());
  if (depths == nullptr) return p;
  p.data = oa::project_path(*inst_, M.grid(), *depths);
  const oa::DataSet& d = p.data;
  const int m = static_cast<int>(d.size());
  if (m == 0) return p;

  oa_gain(M, d, p.gain, p.noise_sd);

  // Steps 1-3: truths, simulated CTD data (noise per raw sample), posterior means.
  std::unordered_map<int, int> where;
  for (int a = 0; a < m; ++a) where[d[a].node] = a;
  const auto samples = oa::sample_path(*inst_, *depths);
  const double rw_sd = std::sqrt(inst_->svp.noise_variance);
  for (int t = 0; t < T; ++t) {
    auto rng = stream(opt_.seed, t, -1, 0);
    std::normal_distribution<double> nd;
    Eigen::MatrixXd X;
    sampler_.sample(rng, X);
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(m), cnt = Eigen::VectorXd::Zero(m);
    for (const auto& s : samples) {
      const auto it = where.find(M.grid().nearest(s.x(), s.y()));
      if (it == where.end()) throw std::logic_error("mc_tl: a raw CTD sample maps to no datum of project_path");
      sum[it->second] += rw_sd * nd(rng);
      cnt[it->second] += 1;
    }
    Eigen::VectorXd data(m);
    for (int a = 0; a < m; ++a) {
      const int node = d[a].node;
      data[a] = M.node_mean(node) + sampler_.node(X, node) + sum[a] / cnt[a];
    }
    p.cplus[t] = M.posterior_mean(d, data);
    p.data_values.push_back(std::move(data));
  }
  return p;
}

void MonteCarloTl::realization(const McPrepared& p, int t, int k, Eigen::VectorXd& ck, Eigen::MatrixXd& X) const {
  McScratch s;
  s.X.swap(X);
  realization(p, t, k, ck, s);
  X.swap(s.X);
}

void MonteCarloTl::realization(const McPrepared& p, int t, int k, Eigen::VectorXd& ck, McScratch& s) const {
  const int n = model_->size(), m = static_cast<int>(p.data.size());
  auto rng = p.own_stream ? stream(p.stream_seed, 0, k, 1) : stream(opt_.seed, t, k, 1);
  std::normal_distribution<double> nd;
  Eigen::MatrixXd& X = s.X;
  sampler_.sample(rng, X, s.Z, s.SZ);
  ck.resize(n);
  for (int i = 0; i < n; ++i) ck[i] = p.cplus[t][i] + sampler_.svp(X, i);
  if (p.unresolved_sd > 0)
    for (int i = 0; i < n; ++i) ck[i] += p.unresolved_sd * nd(rng);
  if (m > 0) {
    Eigen::VectorXd& xd = s.xd;
    xd.resize(m);
    for (int a = 0; a < m; ++a) xd[a] = sampler_.node(X, p.data[a].node) + p.noise_sd[a] * nd(rng);
    ck.noalias() -= p.gain_matrix() * xd;
  }
}

McTruthResult MonteCarloTl::posterior_given_data(const oa::DataSet& d, const Eigen::VectorXd& values, int R,
                                                 std::uint64_t stream_seed, Field field) const {
  if (R < 2) throw std::invalid_argument("mc_tl posterior_given_data: realizations = " + std::to_string(R) +
                                         ": expected >= 2");
  McPrepared p;
  p.unresolved_sd = opt_.unresolved ? std::sqrt(inst_->svp.unresolved_variance) : 0.0;
  p.own_stream = true;
  p.stream_seed = stream_seed;
  std::shared_ptr<const Gain> g;
  const Eigen::VectorXd cplus = cplus_given_data(d, values, &g);
  if (!d.empty()) {
    p.data = d;
    p.gain_view = &g->K;  // g keeps the cache entry alive through run()
    p.noise_sd = g->noise_sd;
  }
  p.cplus.assign(1, cplus);
  const McResult r = run(p, R, field, false, nullptr, nullptr);
  return {r.value, r.std_error, r.pe_runs};
}

Eigen::VectorXd MonteCarloTl::cplus_given_data(const oa::DataSet& d, const Eigen::VectorXd& values,
                                               std::shared_ptr<const Gain>* gain) const {
  if (values.size() != static_cast<Eigen::Index>(d.size()))
    throw std::invalid_argument("mc_tl posterior_given_data: " + std::to_string(values.size()) +
                                " datum values for " + std::to_string(d.size()) + " data: expected one per datum");
  const oa::OaModel& M = *model_;
  Eigen::VectorXd cplus = M.prior_mean();
  if (d.empty()) return cplus;
  auto g = gain_cache_->get(d, [&] {
    Gain out;
    oa_gain(M, d, out.K, out.noise_sd);
    return out;
  });
  Eigen::VectorXd innov(static_cast<Eigen::Index>(d.size()));
  for (std::size_t a = 0; a < d.size(); ++a)
    innov[static_cast<Eigen::Index>(a)] = values[static_cast<Eigen::Index>(a)] - M.node_mean(d[a].node);
  cplus.noalias() += g->K * innov;
  if (gain) *gain = std::move(g);
  return cplus;
}

Eigen::VectorXd MonteCarloTl::posterior_mean_given_data(const oa::DataSet& d, const Eigen::VectorXd& values) const {
  return cplus_given_data(d, values, nullptr);
}

McResult MonteCarloTl::run(const McPrepared& p, int R, Field field, bool keep, Eigen::VectorXd* tl_map,
                           Eigen::VectorXd* tlr_map) const {
  const double t0 = now_s();
  const oa::OaModel& M = *model_;
  const int n = M.size(), q = setup_.grid.size(), T = static_cast<int>(p.cplus.size());

  // Steps 5-6: realizations and PE runs, over threads.
  McResult out;
  out.per_truth.assign(T, 0.0);
  std::vector<Eigen::MatrixXd> S(T, Eigen::MatrixXd(R, q));
  std::vector<Eigen::MatrixXd> S_other;  // the other field, for the a-priori maps
  const bool both = tl_map != nullptr || tlr_map != nullptr;
  if (both) S_other.assign(T, Eigen::MatrixXd(R, q));
  const int jobs = T * R;
  // Under MPI each rank runs its share of the (truth, realization) jobs (areabench/distribute.hpp)
  // and every rank receives every row of S: step 7 below is the same arithmetic on every rank.
  dist::Split split("mc_tl realizations", jobs, both ? 2 * q : q);
  const std::vector<int>& mine = split.local_jobs();
  split.run(
      [&] {
        // One leased PE workspace per thread (WorkerPool); a job is one (truth, realization).
        parallel_jobs(
            static_cast<int>(mine.size()), resolve_threads(opt_.threads),
            [&] { return WorkerLease(workers_->mutex, workers_->idle, setup_); },
            [&](WorkerLease& lease, int i) {
              McWorker& w = *lease;
              const int job = mine[i];
              const int t = job / R, k = job % R;
              realization(p, t, k, w.ck, w.scratch);
              for (int j = 0; j < n; ++j) w.c[M.svp_grid_index(j)] = w.ck[j];
              solve_tl(w.solver, setup_, w.c, w.res, w.field);
              const TlField& f = w.field;
              S[t].row(k) = (field == Field::Tlr ? f.tlr_db : f.tl_db).transpose();
              if (both) S_other[t].row(k) = (field == Field::Tlr ? f.tl_db : f.tlr_db).transpose();
            });
      },
      [&](int job, double* row) {
        const int t = job / R, k = job % R;
        for (int j = 0; j < q; ++j) row[j] = S[t](k, j);
        if (both)
          for (int j = 0; j < q; ++j) row[q + j] = S_other[t](k, j);
      },
      [&](int job, const double* row) {
        const int t = job / R, k = job % R;
        for (int j = 0; j < q; ++j) S[t](k, j) = row[j];
        if (both)
          for (int j = 0; j < q; ++j) S_other[t](k, j) = row[q + j];
      });

  // Step 7.
  const Eigen::VectorXd& w = setup_.grid.weights;
  out.samples = std::move(S);
  const McEstimate e = mc_estimate(out, w, R);
  out.value = e.value;
  out.std_error = e.std_error;
  auto var_map = [&](const std::vector<Eigen::MatrixXd>& SS) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(q);
    for (const auto& s : SS) {
      const Eigen::RowVectorXd mean = s.colwise().mean();
      v += ((s.rowwise() - mean).colwise().squaredNorm() / (R - 1)).transpose();
    }
    return Eigen::VectorXd(v / static_cast<double>(SS.size()));
  };
  for (int t = 0; t < T; ++t) out.per_truth[t] = weighted_variance(out.samples[t], w, R);
  out.variance_map = var_map(out.samples);
  if (both) {
    const Eigen::VectorXd other = var_map(S_other);
    if (tl_map) *tl_map = field == Field::Tl ? out.variance_map : other;
    if (tlr_map) *tlr_map = field == Field::Tlr ? out.variance_map : other;
  }
  if (!keep) out.samples.clear();
  out.pe_runs = jobs;
  out.seconds = now_s() - t0;
  return out;
}

namespace {
McOptions test_stream_options(McOptions o) {
  if (o.seeding == Seeding::Legacy) return o;
  o.seed = stream_seed("test", o.test_key);
  if (o.test_truths > 0) o.truths = o.test_truths;
  return o;
}
}  // namespace

McTlObjective::McTlObjective(const Instance& inst, McOptions opt, Field field)
    : mc_(inst, test_stream_options(opt)), choice_opt_(opt), field_(field), unit_(tl_variance_unit(inst)) {
  choice_opt_.seed = stream_seed("validation", opt.seed);
}

const MonteCarloTl& McTlObjective::choice_engine() {
  if (choice_opt_.seeding == Seeding::Legacy) return mc_;
  if (!choice_) choice_ = std::make_unique<MonteCarloTl>(mc_.instance(), choice_opt_);
  return *choice_;
}

std::vector<ObjectiveValue> McTlObjective::details(const Solution& s) const {
  const McResult r = mc_.posterior(s.depths_m, field_);
  return {
      {"mc_tl.posterior", r.value, unit_},
      {"mc_tl.std_error", r.std_error, unit_},
      {"mc_tl.pe_runs", static_cast<double>(r.pe_runs), ""},
  };
}

const ParamSet<McOptions>& mc_params() {
  static const ParamSet<McOptions> ps = [] {
    ParamSet<McOptions> s("mc_tl");
    // Memory: truths x realizations x TL points doubles of samples; time: truths x realizations PE runs.
    s.add("truths", &McOptions::truths, "simulated true oceans T (Eq. 5.23 expectation)")
        .range(1, 1000)
        .limit_env("AREABENCH_MC_MAX_TRUTHS");
    s.add("realizations", &McOptions::realizations, "posterior realizations R per truth (PE runs = T*R)")
        .range(2, 10000)
        .limit_env("AREABENCH_MC_MAX_REALIZATIONS");
    s.add("seed", &McOptions::seed,
          "seed of the common random numbers (same truths and noise for every path); seeding=streams: key of the "
          "validation stream that evaluate() (an optimiser's comparisons) reads");
    s.add_enum("seeding", &McOptions::seeding, {{"streams", Seeding::Streams}, {"legacy", Seeding::Legacy}},
               "streams: the reported figure on the test stream (key test_key), comparisons on the validation stream "
               "(key seed); legacy: both on seed (the figures before issue 26)");
    s.add("test_key", &McOptions::test_key,
          "seeding=streams: key of the test stream of the reported figure (nothing that compares paths reads it)");
    s.add("test_truths", &McOptions::test_truths, "seeding=streams: truths of the reported figure (0: truths)")
        .range(0, 1000)
        .limit_env("AREABENCH_MC_MAX_TRUTHS");
    s.add("threads", &McOptions::threads, "worker threads over realizations (0: all cores)")
        .range(0, 256)
        .limit_env("AREABENCH_MAX_THREADS");
    s.add("unresolved", &McOptions::unresolved, "add the unresolved variance Lambda_c2 to posterior realizations");
    return s;
  }();
  return ps;
}

namespace {
struct McObjectiveOptions {
  McOptions mc;
  Field field = Field::Tlr;
};
const ParamSet<McObjectiveOptions>& mc_objective_params() {
  static const ParamSet<McObjectiveOptions> ps = [] {
    ParamSet<McObjectiveOptions> s("mc_tl");
    s.include(mc_params(), [](McObjectiveOptions& o) -> McOptions& { return o.mc; });
    s.add_enum("field", &McObjectiveOptions::field, {{"tlr", Field::Tlr}, {"tl", Field::Tl}}, "tlr (Eq. 5.22) or tl");
    return s;
  }();
  return ps;
}
}  // namespace


ObjectiveInfo mc_tl_info() {
  return {"mc_tl", "dB^2*m^2",
          "Monte-Carlo expected posterior TLr variance E[tr(W var(TLr))] (Eq. 5.23, Ch. 5.3.2); only on request "
          "(areabench evaluate --objective mc_tl)",
          mc_objective_params().specs(),
          [](const Instance&) { return false; },
          [](const Instance& inst, const Params& p) -> std::unique_ptr<Objective> {
            const McObjectiveOptions o = mc_objective_params().read(p);
            // T x R PE runs per path scored, T x R x TL points samples kept.
            const int T = std::max(o.mc.truths, o.mc.test_truths);
            const double runs = static_cast<double>(T) * o.mc.realizations;
            check_mc_options("mc_tl: truths=" + std::to_string(T) + ", realizations=" +
                                 std::to_string(o.mc.realizations),
                             runs, pe_march_ops(inst), runs * tl_point_bound(inst));
            return std::make_unique<McTlObjective>(inst, o.mc, o.field);
          },
          check_pe_setup};
}

}  // namespace areabench::tl
