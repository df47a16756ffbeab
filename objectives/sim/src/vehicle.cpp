#include "areabench/sim/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace areabench::sim {

Controller::~Controller() = default;

YoyoController::YoyoController(int p, double gamma) : p_(p), gamma_(gamma) {
  if (p < 2) throw std::invalid_argument("yoyo controller: p = " + std::to_string(p) + ": expected an integer >= 2");
  if (!(gamma >= 0)) throw std::invalid_argument("yoyo controller: gamma = " + std::to_string(gamma) + ": expected >= 0 (s^-1; inf allowed)");
}

void YoyoController::reset(const Instance&) {
  armed_ = false;
  dir_ = +1;
  leg_start_ = 0;
  last_ = std::numeric_limits<double>::quiet_NaN();
}

int YoyoController::direction(const VehicleState& state, const std::vector<TrackSample>& samples) {
  const int n = static_cast<int>(samples.size());
  if (state.direction != dir_) {  // the simulator forced a turn (or refused ours): a new leg
    dir_ = state.direction;
    armed_ = false;
    leg_start_ = n - 1;  // the newest sample was taken after the turn
  }
  last_ = std::numeric_limits<double>::quiet_NaN();
  if (n - leg_start_ < p_) return dir_;
  // Least-squares slope b of c = a + b z over the last p samples, centred sums.
  const TrackSample* w = samples.data() + (n - p_);
  double zm = 0, cm = 0;
  for (int i = 0; i < p_; ++i) {
    zm += w[i].z_m;
    cm += w[i].c_m_s;
  }
  zm /= p_;
  cm /= p_;
  double szz = 0, szc = 0;
  for (int i = 0; i < p_; ++i) {
    const double dz = w[i].z_m - zm;
    szz += dz * dz;
    szc += dz * (w[i].c_m_s - cm);
  }
  if (!(szz > 1e-18 * p_)) return dir_;  // all at one depth: no gradient estimate
  last_ = std::abs(szc / szz);
  if (last_ > gamma_) {
    armed_ = true;
  } else if (armed_) {
    armed_ = false;
    dir_ = -dir_;
    leg_start_ = n - 1;  // the apex sample starts the new leg
  }
  return dir_;
}

namespace {

struct Envelope {
  const Instance& inst;
  double ub, lb, clear;
  // Deepest allowed depth at range r and whether the seabed (not LB) sets it.
  double lower(double r, bool* seabed = nullptr) const {
    const double zs = inst.section.seabed_depth(r) - clear;
    if (seabed) *seabed = zs < lb;
    return std::min(lb, zs);
  }
};

}  // namespace

Track fly(const Instance& inst, Controller& ctl, const TruthField& truth, const TruthSet& noise, int t, FlyOptions opt) {
  const Auv& A = inst.auv;
  if (!(opt.r_end_m >= 0))
    throw std::invalid_argument("fly: r_end_m = " + std::to_string(opt.r_end_m) + ": expected >= 0 m (0: the section's max range)");
  const double r_end = opt.r_end_m > 0 ? opt.r_end_m : inst.section.max_range_m;
  const double th = A.max_pitch_deg * 3.141592653589793 / 180.0;
  const double h = A.sample_spacing_m(), dt = 1.0 / A.ctd_rate_hz;
  const double cs = std::cos(th), sn = std::sin(th);
  if (!(h > 0) || !(cs > 0) || !(sn > 0))
    throw std::invalid_argument("fly: expected speed > 0, CTD rate > 0 and 0 < max pitch < 90 deg");
  const Envelope env{inst, A.depth_min_m, A.depth_max_m, A.seabed_clearance_m};

  Track tr;
  tr.samples.reserve(static_cast<std::size_t>(r_end / (h * cs)) + 2);
  VehicleState st;
  st.r_m = 0;
  st.z_m = std::clamp(A.start_depth_m, env.ub, std::max(env.ub, env.lower(0)));
  st.t_s = 0;
  st.direction = +1;
  tr.vertices.emplace_back(st.r_m, st.z_m);
  tr.kinds.push_back(VertexKind::Start);
  ctl.reset(inst);
  long long k = 0;  // samples taken
  for (;;) {
    tr.samples.push_back({st.r_m, st.z_m, truth.c(st.r_m, st.z_m) + noise.noise_at(t, st.r_m, st.z_m), st.t_s});
    ++k;
    if (st.r_m >= r_end - 1e-9) break;
    const int want = ctl.direction(st, tr.samples) >= 0 ? +1 : -1;
    if (want != st.direction) {
      // An adaptive turn is refused only when it would leave the envelope at once.
      const bool blocked = want > 0 ? st.z_m >= env.lower(st.r_m) - 1e-12 : st.z_m <= env.ub + 1e-12;
      if (!blocked) {
        st.direction = want;
        tr.vertices.emplace_back(st.r_m, st.z_m);
        tr.kinds.push_back(VertexKind::Adaptive);
      }
    }
    // Fly one sample interval (arc length h), turning at the envelope, stopping at r_end.
    double rem = h;
    bool end = false;
    if (st.r_m + rem * cs > r_end + 1e-9) {
      rem = (r_end - st.r_m) / cs;
      end = true;
    }
    for (int guard = 0; rem > 0 && guard < 8; ++guard) {
      const double r1 = st.r_m + rem * cs;
      const double z1 = st.z_m + st.direction * rem * sn;
      if (st.direction < 0) {
        if (z1 < env.ub) {
          const double s = std::max(0.0, (st.z_m - env.ub) / sn);
          st.r_m += s * cs;
          st.z_m = env.ub;
          rem -= s;
          st.direction = +1;
          tr.vertices.emplace_back(st.r_m, st.z_m);
          tr.kinds.push_back(VertexKind::UpperBound);
          continue;
        }
        // Climbing but the seabed rises faster than the vehicle: follow the envelope.
        st.r_m = r1;
        st.z_m = std::max(env.ub, std::min(z1, env.lower(r1)));
        rem = 0;
        break;
      }
      bool seabed = false;
      const double lo1 = env.lower(r1, &seabed);
      if (z1 > lo1) {
        // Crossing of z(s) = z + s·sinθ with the envelope, taken linear over the step.
        const double g0 = st.z_m - env.lower(st.r_m), g1 = z1 - lo1;
        const double s = g0 >= 0 ? 0.0 : rem * (-g0) / (g1 - g0);
        st.r_m += s * cs;
        st.z_m = std::max(env.ub, std::min(st.z_m + s * sn, env.lower(st.r_m, &seabed)));
        rem -= s;
        st.direction = -1;
        tr.vertices.emplace_back(st.r_m, st.z_m);
        tr.kinds.push_back(seabed ? VertexKind::Seabed : VertexKind::LowerBound);
        continue;
      }
      st.r_m = r1;
      st.z_m = z1;
      rem = 0;
    }
    if (rem > 0) {  // envelope collapsed (UB meets the bottom): move on horizontally
      st.r_m += rem * cs;
      st.z_m = std::max(env.ub, std::min(st.z_m, env.lower(st.r_m)));
    }
    if (end) {
      st.r_m = r_end;
      break;
    }
    if (st.r_m > r_end - 1e-9) st.r_m = std::min(st.r_m, r_end);
    st.t_s = static_cast<double>(k) * dt;
  }
  tr.vertices.emplace_back(st.r_m, st.z_m);
  tr.kinds.push_back(VertexKind::End);
  return tr;
}

Track fly(const Instance& inst, Controller& ctl, const TruthSet& truths, int t, FlyOptions opt) {
  return fly(inst, ctl, *truths.shared_truth(t), truths, t, opt);
}

}  // namespace areabench::sim
