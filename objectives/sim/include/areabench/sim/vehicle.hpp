#pragma once
// The vehicle simulator and its controllers (issue 9; thesis Ch. 6.3, 8.4).
//
// fly(): the vehicle starts at r = 0, z = auv.start_depth_m, diving, and moves at speed v along
// straight legs at the maximum pitch θ (a vertical-plane triangular wave, pattern 2 of Fig. 6-2).
// A CTD sample (truth at the exact position + noise_at, truth.hpp) is taken at t = 0, dt, 2dt, ...
// (continuous clock, arc-length spacing v·dt) while r <= r_end. After every sample the controller
// chooses the direction until the next sample; a change becomes an Adaptive vertex at the sample
// position. Between samples the simulator enforces the envelope UB <= z <= min(LB, seabed(r) -
// clearance): reaching it turns the vehicle (UpperBound / LowerBound / Seabed vertex at the exact
// crossing, the rest of the step flown in the new direction), whatever the controller wants.
// If the seabed rises faster than the vehicle can climb at θ, z follows the envelope (clamped;
// the pitch is then exceeded; never on the bundled instances). The run ends at r_end with an End
// vertex (no extra sample there).
#include <limits>
#include <vector>

#include "areabench/instance.hpp"
#include "areabench/sim/track.hpp"
#include "areabench/sim/truth.hpp"

namespace areabench::sim {

struct VehicleState {
  double r_m = 0, z_m = 0, t_s = 0;
  int direction = +1;  // +1 down (diving), -1 up (climbing)
};

class Controller {
 public:
  virtual ~Controller();
  virtual void reset(const Instance& inst) = 0;
  // Called after every CTD sample (the newest is samples.back()); returns the direction (+1
  // dive, -1 climb) to fly until the next sample. state.direction is the current direction,
  // after any turn the simulator forced since the previous call.
  virtual int direction(const VehicleState& state, const std::vector<TrackSample>& samples) = 0;
};

// Thermocline-oriented yoyo (Ch. 6.3, pattern 2 of Fig. 6-2). |∂c/∂z| is the slope of the
// least-squares line c = a + b·z through the last p samples. On each leg: once the estimate has
// risen above γ and then falls back to <= γ, the vehicle has crossed the gradient layer and
// turns (diving: below the thermocline, turns up; climbing: above it, turns down).
// Choices where the thesis is silent (tested in tests/sim):
//  - sliding window: the estimate is refreshed at every sample from the last p samples;
//  - the window is restarted at every turn, adaptive or forced: it holds samples of the current
//    leg only (the apex sample starts the new leg), and the "risen above γ" flag is reset. Without
//    the restart, an estimate that has just fallen to γ re-crosses it by noise right after the
//    turn and the vehicle chatters (legs of 1-2 samples, seen on mb06-b5); with it every adaptive
//    leg is at least p samples long;
//  - before p samples of the current leg exist there is no estimate and no adaptive turn;
//  - starting inside the gradient layer: the first estimate > γ sets the flag at once, so the
//    vehicle turns up when it leaves the layer below (the thesis assumes a start above it);
//  - a window whose depths are all equal has no estimate (no turn).
// γ = +inf never turns adaptively: the non-adaptive UB-LB yoyo of Ch. 8.4.
class YoyoController : public Controller {
 public:
  YoyoController(int p, double gamma_per_s);  // p >= 2, γ >= 0 (s⁻¹); else std::invalid_argument
  void reset(const Instance& inst) override;
  int direction(const VehicleState& state, const std::vector<TrackSample>& samples) override;
  int p() const { return p_; }
  double gamma() const { return gamma_; }
  // Last estimate |b| (s⁻¹), NaN when none exists.
  double last_gradient() const { return last_; }

 private:
  int p_;
  double gamma_;
  bool armed_ = false;
  int dir_ = +1;
  int leg_start_ = 0;  // index of the first sample of the current leg
  double last_ = std::numeric_limits<double>::quiet_NaN();
};

struct FlyOptions {
  double r_end_m = 0;  // 0: the section's max range
};

// Flies `controller` in truth t (truth and noise from `truths`); see the file comment.
Track fly(const Instance& inst, Controller& controller, const TruthSet& truths, int t, FlyOptions opt = {});
// The same in a given truth field (avoids redrawing it when several controllers fly truth t).
Track fly(const Instance& inst, Controller& controller, const TruthField& truth, const TruthSet& noise, int t,
          FlyOptions opt = {});

}  // namespace areabench::sim
