#include "reference/open_loop_check.h"

#include <algorithm>

#include "common/error.h"
#include "reference/impact_map.h"

namespace dircon::reference {

bool OpenLoopCheck::ok() const {
  return std::all_of(modes.begin(), modes.end(), [](const ModeDeviation& m) { return m.failure.empty(); });
}

OpenLoopCheck checkOpenLoop(const multibody::Model& model, const trajectory::Trajectory& plan,
                            const IdaOptions& options) {
  plan.checkModel("checkOpenLoop", model);
  OpenLoopCheck check;
  for (int j = 0; j < plan.numModes(); ++j) {
    const trajectory::Mode& M = plan.mode(j);
    ModeDeviation dev;
    dev.mode = M.name;
    dev.knot_times = M.knot_times;
    IdaResult ref;
    try {
      ref = replayMode(model, plan, j, M.knot_times, options);
    } catch (const ArgumentError& e) {  // the plan's first state of the mode is off its manifold
      ref.status = IntegratorStatus::kOther;
      ref.message = e.what();
    }
    if (!ref.ok()) {
      dev.failure = std::string(toString(ref.status)) + ": " + ref.message;
    } else {
      dev.deviation.resize(M.knot_times.size());
      for (int k = 0; k < M.knot_times.size(); ++k)
        dev.deviation(k) = (ref.x.col(k) - M.state.value(M.knot_times(k))).cwiseAbs().maxCoeff();
      dev.max_deviation = dev.deviation.maxCoeff();
      dev.end_deviation = dev.deviation(dev.deviation.size() - 1);
      check.max_deviation = std::max(check.max_deviation, dev.max_deviation);
    }
    check.modes.push_back(dev);
    if (j == 0) continue;
    const trajectory::Mode& prev = plan.mode(j - 1);
    JumpDeviation jump;
    jump.into = j;
    for (const auto& c : M.contacts)
      jump.impact = jump.impact || std::find(prev.contacts.begin(), prev.contacts.end(), c) == prev.contacts.end();
    const Eigen::VectorXd x_minus = prev.state.value(prev.endTime());
    const Eigen::VectorXd x_plus =
        jump.impact ? impactMap(model, multibody::makeConstraintSet(model, M.contacts), x_minus).x_plus : x_minus;
    jump.deviation = (x_plus - M.state.value(M.startTime())).cwiseAbs().maxCoeff();
    check.max_deviation = std::max(check.max_deviation, jump.deviation);
    check.jumps.push_back(jump);
  }
  return check;
}

}  // namespace dircon::reference
