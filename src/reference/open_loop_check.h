#pragma once
// The open-loop accuracy check of a plan (issue 6): how well the plan's
// states follow from its inputs under the true constrained dynamics.
//
// Per mode j: IDA (integrateIda through replayMode) from the plan's first
// state of the mode, x(t_start,j), under the plan's first-order-hold input,
// the mode's contacts held and the forces the reference's own constrained
// dynamics give (the plan's forces are not used); deviation at knot k
//   e_k = max_i |x_ref,i(t_k) − x_plan,i(t_k)|     (mixed units: m|rad, m/s|rad/s)
// at every knot of the mode, and e at its end (the last knot).
// Per jump into mode j: the impact map (multibody/impact_map.h) applied to
// the plan's pre-jump state x⁻ (end of mode j − 1) onto mode j's set if it
// adds contacts (else v⁺ = v⁻), deviation max_i |x⁺_ref,i − x⁺_plan,i| from
// the plan's first state of mode j.
// Each mode restarts from the plan's state, so a deviation measures the
// plan's own error over that mode, not one accumulated before it.
//
// Per segment [t_k, t_{k+1}] of mode j: IDA from the plan's knot state
// x(t_k) under the segment's first-order-hold input; deviation at the next knot
//   s_k = max_i |x_ref,i(t_{k+1}) − x_plan,i(t_{k+1})|        (k = 0 … K − 2),
// and the same split by unit (trajectory::SegmentError): the max over q
// (m | rad) and the max over v (m/s | rad/s), s_k = max of the two.
// Over a mode, an open-loop replay amplifies any error like the mode's
// unstable dynamics, e^{μ t} (the planar walk's single support: μ ≈ 40/s,
// ×e^{26} over 0.65 s, so e_k reaches O(1) whatever the plan), whereas s_k
// sees one step only: the plan's local (one-step) error, which is what
// distinguishes transcriptions of the same gait (a plan of order p has
// s_k = O(h^{p+1})).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "multibody/model.h"
#include "reference/ida_reference.h"
#include "trajectory/segment_error.h"
#include "trajectory/trajectory.h"

namespace dircon::reference {

struct ModeDeviation {
  std::string mode;
  Eigen::VectorXd knot_times;  ///< the plan's knots of the mode
  Eigen::VectorXd deviation;   ///< e_k at each knot (empty if the replay failed)
  double max_deviation = 0.0;  ///< max_k e_k
  double end_deviation = 0.0;  ///< e at the mode's last knot
  /// s_k, k = 0 … K − 2: each segment replayed from its own first knot,
  /// deviation at its last (empty if a segment's replay failed).
  Eigen::VectorXd segment_deviation;
  double max_segment_deviation = 0.0;  ///< max_k s_k
  /// s_k split into its position and velocity parts (same segments, same
  /// replay; empty segments if segment_deviation is).
  trajectory::ModeSegmentErrors segment_errors;
  std::string failure;         ///< empty, or why IDA failed (status and message), mode or segment replay
};

struct JumpDeviation {
  int into = 1;         ///< the jump into mode `into`
  bool impact = false;  ///< mode `into` adds contacts
  double deviation = 0.0;
};

struct OpenLoopCheck {
  std::vector<ModeDeviation> modes;
  std::vector<JumpDeviation> jumps;
  double max_deviation = 0.0;  ///< over every knot of every mode and every jump
  double max_segment_deviation = 0.0;  ///< max of s_k over every segment of every mode
  bool ok() const;             ///< no replay failed
  /// The per-segment errors of every mode, in mode order (a failed mode's
  /// entry has no segments).
  trajectory::PlanSegmentErrors segmentErrors() const;
};

/// Throws ArgumentError if the plan is not one of `model`; an IDA failure,
/// or a mode whose first state is off its constraint manifold by more than
/// options.manifold_tolerance, is recorded in the mode's `failure`, never
/// thrown.
OpenLoopCheck checkOpenLoop(const multibody::Model& model, const trajectory::Trajectory& plan,
                            const IdaOptions& options);

}  // namespace dircon::reference
