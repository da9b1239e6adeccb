#pragma once
// The per-segment accuracy of a plan (issue 18), one type for every source of
// it: the IDA replay of each knot segment (reference/open_loop_check.h) and
// the a-posteriori estimate that needs no IDA run, which mesh refinement
// reads. Segment k of a mode with K knots is [t_k, t_{k+1}], k = 0 … K − 2;
// each error is the max-abs over the coordinates of the plan's state at
// t_{k+1} against the dynamics followed from x(t_k), split by unit.
#include <string>
#include <vector>

namespace dircon::trajectory {

struct SegmentError {
  double position = 0.0;  ///< max_i |q error_i| [m | rad]
  double velocity = 0.0;  ///< max_i |v error_i| [m/s | rad/s]
};

struct ModeSegmentErrors {
  std::string mode;
  std::vector<SegmentError> segments;  ///< K − 1 entries, segment k = [t_k, t_{k+1}]
};

/// One entry per mode of the plan, in the plan's mode order.
using PlanSegmentErrors = std::vector<ModeSegmentErrors>;

}  // namespace dircon::trajectory
