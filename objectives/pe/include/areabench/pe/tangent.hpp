// Tangent-linear (forward-mode) derivative of TL / TLr with respect to the water sound speed at
// the nodes of an SVP grid (thesis Eq. 5.28-5.30: the matrix A = ∂TLr/∂c).
//
// The water field is the bilinear SoundSpeedGrid of the problem; column j of the Jacobian is the
// derivative with respect to c_mps[j]. The march is differentiated exactly (same discretisation,
// same Padé stages, same self-starter, same depth/range interpolation): for every stage
// R w = S u the tangent solves R dw = S du + dA·(num·u - den·w), reusing the primal
// factorisation. A column's tangent stays zero, and costs nothing, until the first range step
// whose mid-range lies inside its node's range support; nodes whose depth support has no water
// point never start. Cost: about (1 + 1.5·mean active columns) primal marches.
#pragma once

#include <Eigen/Core>

#include "areabench/pe/input.hpp"
#include "areabench/pe/solver.hpp"

namespace areabench::pe {

struct TlJacobian {
  // TLr (request.range_average_alpha > 0) or TL (alpha = 0), dB, n_depths × n_ranges as
  // Result::tlr_db / Result::tl_db.
  Eigen::MatrixXd value_db;
  // d value / d c, dB per m/s: row d + n_depths·q (receiver depth d, receiver range q, i.e.
  // value_db in column-major order), column = index into SoundSpeedGrid::c_mps.
  Eigen::MatrixXd d_value_dc;
};

// Receives the Jacobian one receiver range at a time, as soon as the march has passed the last
// range step that range's value depends on (its TLr window, or the two steps TL interpolates).
// Ranges arrive in the order their windows close, not in index order; every range arrives once.
class TangentRowSink {
 public:
  virtual ~TangentRowSink() = default;
  // value_db: the nd receiver depths at range index q (dB); d_value_dc: nd x (SVP grid nodes),
  // dB per m/s. Both are valid only during the call.
  virtual void on_range(int q, const Eigen::Ref<const Eigen::VectorXd>& value_db,
                        const Eigen::Ref<const Eigen::MatrixXd>& d_value_dc) = 0;
};

struct TangentOptions {
  int threads = 1;  // worker threads sharing the tangent columns (>= 1); results do not depend on it
  // Streaming: with a sink, the rows of a range go to it when complete and are then dropped
  // (memory: the ranges whose windows are open, not the whole matrix); the returned
  // TlJacobian then has value_db filled and an empty d_value_dc. Same numbers either way.
  TangentRowSink* sink = nullptr;
};

// problem.environment.water_field must hold a SoundSpeedGrid; request supplies the receiver
// grid (receiver_ranges_m, receiver_depths_m) and α; its other fields are ignored.
// Throws std::invalid_argument on a bad problem or request.
TlJacobian tl_jacobian(const Problem& problem, const OutputRequest& request, const TangentOptions& options = {});

}  // namespace areabench::pe
