#include "experiment/plan_accuracy.h"

#include <algorithm>
#include <sstream>

#include "transcription/error_estimate.h"

namespace dircon::experiment {

std::optional<reference::IdaOptions> openLoopOptions(const TrajectoryProblem& p) {
  if (!p.open_loop) return std::nullopt;
  reference::IdaOptions ida = *p.open_loop;
  ida.manifold_tolerance = std::max(ida.manifold_tolerance, p.success_violation);
  return ida;
}

std::string segmentErrorText(const std::string& label, const trajectory::Trajectory& plan,
                             const trajectory::PlanSegmentErrors& errors) {
  std::ostringstream os;
  for (size_t j = 0; j < errors.size(); ++j) {
    const trajectory::ModeSegmentErrors& e = errors[j];
    os << label << ": mode " << e.mode << ": ";
    const int k = transcription::worstSegment(e);
    if (k < 0) {
      os << "no segments\n";
      continue;
    }
    const Eigen::VectorXd& t = plan.mode(static_cast<int>(j)).knot_times;
    const trajectory::SegmentError most = transcription::maxSegmentError(e);
    os << "worst segment " << k << " (t " << t(k) << " .. " << t(k + 1) << " s): position "
       << e.segments[k].position << ", velocity " << e.segments[k].velocity << "; max position " << most.position
       << ", velocity " << most.velocity << "\n";
  }
  return os.str();
}

}  // namespace dircon::experiment
