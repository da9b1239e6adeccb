#pragma once
// The a-posteriori per-segment error estimate of a plan (issue 18; paper
// §III-A, eqs. 8-10): how far each knot segment's end state is from what the
// constrained dynamics gives from its start, without an IDA run. Mesh
// refinement reads it (segment k of a mode is [t_k, t_{k+1}], the same
// indexing as the IDA replay of reference/open_loop_check.h).
//
// Method: per segment [t_k, t_{k+1}] of mode j, fixed-step classical RK4 of
// the constrained dynamics (multibody::constrainedForwardDynamics: the
// mode's contacts held, the model's loops; forces from the dynamics, not the
// plan's) from the plan's knot state x(t_k), under the plan's first-order-hold
// input; the steps never straddle an input breakpoint (its slope jumps
// there), and each piece between breakpoints gets
//   n = max(min_substeps, ceil(length / max_substep))
// equal steps. The estimate is the difference at t_{k+1} to the plan's knot
// state, max-abs over q (position) and over v (velocity) — the same quantity
// as the IDA segment replay, at RK4's accuracy O((h/n)^4) instead of IDA's
// tolerance (the acceleration-level constraint lets φ drift by the same
// order; nothing projects it back, and over one segment that is below the
// estimate's own error). Why this and not the spline's collocation residual
// integrated over the segment, the measured comparison with the IDA replay
// on the four stored plans and the cost (0.1–0.5 ms per segment against
// 5–20 ms for the replay) are in src/transcription/README.md ("A-posteriori error
// estimate").
//
// Deterministic (fixed steps, no adaptivity). A segment whose integration
// cannot be evaluated (the dynamics throw, e.g. a non-finite state after an
// unstable blow-up) or ends non-finite gets +∞ in both parts: an unbounded
// error, never a small number.
#include "multibody/model.h"
#include "trajectory/segment_error.h"
#include "trajectory/trajectory.h"

namespace dircon::transcription {

struct ErrorEstimateOptions {
  /// RK4 steps per piece of a segment, at least (≥ 1). The defaults (8,
  /// 5 ms) size the four stored plans' segments within 1 % of the IDA
  /// replay at 0.1–0.5 ms CPU per segment; (4, 10 ms) within 20 % at half
  /// the cost (src/transcription/README.md).
  int min_substeps = 8;
  double max_substep = 0.005;  ///< longest RK4 step [s] (> 0)
};

/// One entry per mode of `plan`, K − 1 segments each. Throws ArgumentError if
/// the plan is not one of `model` (Trajectory::checkModel) or an option is out
/// of range (naming it).
trajectory::PlanSegmentErrors estimateSegmentErrors(const multibody::Model& model, const trajectory::Trajectory& plan,
                                                    const ErrorEstimateOptions& options = {});

/// max over the segments of every mode, per part (0 for a plan without segments).
trajectory::SegmentError maxSegmentError(const trajectory::PlanSegmentErrors& errors);
/// The part-wise max over one mode's segments.
trajectory::SegmentError maxSegmentError(const trajectory::ModeSegmentErrors& errors);
/// The segment with the largest max(position, velocity) (mixed units, as the
/// replay's segment_deviation); the first on a tie, −1 without segments.
int worstSegment(const trajectory::ModeSegmentErrors& errors);

}  // namespace dircon::transcription
