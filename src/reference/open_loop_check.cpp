#include "reference/open_loop_check.h"

#include <algorithm>

#include "common/error.h"
#include "multibody/constraints.h"
#include "multibody/impact_map.h"

namespace dircon::reference {
using integration::IntegratorStatus;

namespace {

/// The plan's input restricted to [t0, t1] (its breakpoints inside, and the
/// values at both ends): the same signal over that interval.
FirstOrderHold restricted(const FirstOrderHold& u, double t0, double t1) {
  std::vector<double> times{t0};
  for (int i = 0; i < u.numKnots(); ++i)
    if (u.times()(i) > t0 && u.times()(i) < t1) times.push_back(u.times()(i));
  times.push_back(t1);
  const Eigen::VectorXd t = Eigen::Map<const Eigen::VectorXd>(times.data(), static_cast<Eigen::Index>(times.size()));
  Eigen::MatrixXd values(u.nu(), t.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) values.col(i) = u.value(t(i));
  return FirstOrderHold(t, values);
}

/// IDA over [t_k, t_{k+1}] from the plan's state at t_k; a start off the
/// manifold (ArgumentError) becomes a failed result, never an exception.
IdaResult replaySegment(const multibody::Model& model, const multibody::ConstraintSet& set,
                        const trajectory::Mode& M, int k, const IdaOptions& options) {
  const double t0 = M.knot_times(k), t1 = M.knot_times(k + 1);
  try {
    return integrateIda(model, set, restricted(M.input, t0, t1), M.state.value(t0), Eigen::VectorXd::Constant(1, t1),
                        options);
  } catch (const ArgumentError& e) {
    IdaResult r;
    r.status = IntegratorStatus::kOther;
    r.message = "segment " + std::to_string(k) + ": " + e.what();
    return r;
  }
}

}  // namespace

bool OpenLoopCheck::ok() const {
  return std::all_of(modes.begin(), modes.end(), [](const ModeDeviation& m) { return m.failure.empty(); });
}

trajectory::PlanSegmentErrors OpenLoopCheck::segmentErrors() const {
  trajectory::PlanSegmentErrors out;
  for (const ModeDeviation& m : modes) out.push_back(m.segment_errors);
  return out;
}

OpenLoopCheck checkOpenLoop(const multibody::Model& model, const trajectory::Trajectory& plan,
                            const IdaOptions& options) {
  plan.checkModel("checkOpenLoop", model);
  OpenLoopCheck check;
  for (int j = 0; j < plan.numModes(); ++j) {
    const trajectory::Mode& M = plan.mode(j);
    ModeDeviation dev;
    dev.mode = M.name;
    dev.segment_errors.mode = M.name;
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
      const multibody::ConstraintSet set = multibody::makeConstraintSet(model, M.contacts);
      const Eigen::Index segments = M.knot_times.size() - 1;
      const int nq = plan.nq();
      Eigen::VectorXd s(segments);
      trajectory::ModeSegmentErrors split{M.name, {}};
      for (Eigen::Index k = 0; k < segments && dev.failure.empty(); ++k) {
        const IdaResult seg = replaySegment(model, set, M, static_cast<int>(k), options);
        if (!seg.ok()) {
          dev.failure = std::string(toString(seg.status)) + ": " + seg.message;
          break;
        }
        const Eigen::VectorXd e = (seg.x.col(0) - M.state.value(M.knot_times(k + 1))).cwiseAbs();
        split.segments.push_back({e.head(nq).maxCoeff(), e.tail(nq).maxCoeff()});
        s(k) = e.maxCoeff();
      }
      if (dev.failure.empty() && segments > 0) {
        dev.segment_deviation = s;
        dev.segment_errors = split;
        dev.max_segment_deviation = s.maxCoeff();
        check.max_segment_deviation = std::max(check.max_segment_deviation, dev.max_segment_deviation);
      }
    }
    check.modes.push_back(dev);
    if (j == 0) continue;
    const trajectory::Mode& prev = plan.mode(j - 1);
    JumpDeviation jump;
    jump.into = j;
    for (const auto& c : M.contacts)
      jump.impact = jump.impact || std::find(prev.contacts.begin(), prev.contacts.end(), c) == prev.contacts.end();
    const Eigen::VectorXd x_minus = prev.state.value(prev.endTime());
    Eigen::VectorXd x_plus = x_minus;
    if (jump.impact) {
      multibody::Data<double> data(model);
      x_plus.tail(model.nv()) = multibody::impactMap(model, data, multibody::makeConstraintSet(model, M.contacts),
                                                     x_minus.head(model.nq()), x_minus.tail(model.nv()))
                                    .v_plus;
    }
    jump.deviation = (x_plus - M.state.value(M.startTime())).cwiseAbs().maxCoeff();
    check.max_deviation = std::max(check.max_deviation, jump.deviation);
    check.jumps.push_back(jump);
  }
  return check;
}

}  // namespace dircon::reference
