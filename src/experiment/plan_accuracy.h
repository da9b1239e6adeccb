#pragma once
// The per-segment accuracy of a plan in the experiment layer (issue 18): the
// open-loop IDA options of a config, and the text that names each mode's
// largest position and velocity errors and worst segment, from the
// a-posteriori estimate (transcription/error_estimate.h) and, where run, the IDA
// segment replay (reference/open_loop_check.h). Used by the
// trajectory-optimisation experiment's log and by `dircon audit`.
#include <optional>
#include <string>

#include "experiment/trajectory_config.h"
#include "reference/open_loop_check.h"
#include "trajectory/segment_error.h"
#include "trajectory/trajectory.h"

namespace dircon::experiment {

/// `p`'s open_loop: settings with the manifold tolerance widened to
/// success_violation (a plan holds its constraints to that); nullopt
/// without open_loop:.
std::optional<reference::IdaOptions> openLoopOptions(const TrajectoryProblem& p);

/// One line per mode of `plan` ("<label>: mode M: worst segment k (t a .. b
/// s): position P, velocity V; max position P', velocity V'"), for the
/// per-mode errors `errors` (the estimate's or a replay's; a mode without
/// segments says so).
std::string segmentErrorText(const std::string& label, const trajectory::Trajectory& plan,
                             const trajectory::PlanSegmentErrors& errors);

}  // namespace dircon::experiment
