#include "transcription/error_estimate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/error.h"
#include "multibody/constraints.h"
#include "multibody/dynamics.h"

namespace dircon::transcription {

namespace {

/// ẋ = (v, v̇) of the constrained dynamics at (t, x) under the mode's input.
struct ModeDynamics {
  const multibody::Model& model;
  multibody::ConstraintSet set;
  const trajectory::FirstOrderHold& input;
  mutable multibody::Data<double> data;

  Eigen::VectorXd operator()(double t, const Eigen::VectorXd& x) const {
    const int n = model.nq();
    Eigen::VectorXd xdot(2 * n);
    xdot.head(n) = x.tail(n);
    xdot.tail(n) = multibody::constrainedForwardDynamics<double>(model, data, set, x.head(n), x.tail(n),
                                                                 input.value(t))
                       .vdot;
    return xdot;
  }
};

/// n classical RK4 steps from (t0, x) to t1; u is linear on [t0, t1].
Eigen::VectorXd rk4(const ModeDynamics& f, double t0, double t1, int n, Eigen::VectorXd x) {
  for (int i = 0; i < n; ++i) {
    // Step ends computed, not accumulated: the last one is exactly t1, never past the input's end.
    const double t = t0 + (t1 - t0) * i / n, t_end = i + 1 == n ? t1 : t0 + (t1 - t0) * (i + 1) / n;
    const double h = t_end - t;
    const Eigen::VectorXd k1 = f(t, x);
    const Eigen::VectorXd k2 = f(t + 0.5 * h, x + 0.5 * h * k1);
    const Eigen::VectorXd k3 = f(t + 0.5 * h, x + 0.5 * h * k2);
    const Eigen::VectorXd k4 = f(t_end, x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

/// The segment's pieces: t0, the input breakpoints strictly inside, t1.
std::vector<double> pieces(const trajectory::FirstOrderHold& u, double t0, double t1) {
  std::vector<double> t{t0};
  for (int i = 0; i < u.numKnots(); ++i)
    if (u.times()(i) > t0 && u.times()(i) < t1) t.push_back(u.times()(i));
  t.push_back(t1);
  return t;
}

trajectory::SegmentError segmentError(const ModeDynamics& f, const trajectory::Mode& M, int k,
                                      const ErrorEstimateOptions& o) {
  const double t0 = M.knot_times(k), t1 = M.knot_times(k + 1);
  const int n = f.model.nq();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd x = M.state.value(t0);
  try {
    const std::vector<double> t = pieces(M.input, t0, t1);
    for (size_t i = 0; i + 1 < t.size(); ++i) {
      const int steps = std::max(o.min_substeps, static_cast<int>(std::ceil((t[i + 1] - t[i]) / o.max_substep)));
      x = rk4(f, t[i], t[i + 1], steps, x);
    }
  } catch (const ArgumentError&) {  // a non-finite state inside the dynamics: unbounded error
    return {kInf, kInf};
  }
  const Eigen::VectorXd e = x - M.state.value(t1);
  if (!e.allFinite()) return {kInf, kInf};
  return {e.head(n).cwiseAbs().maxCoeff(), e.tail(n).cwiseAbs().maxCoeff()};
}

}  // namespace

trajectory::PlanSegmentErrors estimateSegmentErrors(const multibody::Model& model, const trajectory::Trajectory& plan,
                                                    const ErrorEstimateOptions& options) {
  plan.checkModel("estimateSegmentErrors", model);
  if (!(options.min_substeps >= 1))
    throw ArgumentError("estimateSegmentErrors: option 'min_substeps' must be >= 1, got " +
                        std::to_string(options.min_substeps));
  if (!(options.max_substep > 0.0) || !std::isfinite(options.max_substep))
    throw ArgumentError("estimateSegmentErrors: option 'max_substep' must be finite and > 0, got " +
                        std::to_string(options.max_substep));
  trajectory::PlanSegmentErrors out;
  for (const trajectory::Mode& M : plan.modes()) {
    const ModeDynamics f{model, multibody::makeConstraintSet(model, M.contacts), M.input, multibody::Data<double>(model)};
    trajectory::ModeSegmentErrors mode{M.name, {}};
    for (int k = 0; k + 1 < M.knot_times.size(); ++k) mode.segments.push_back(segmentError(f, M, k, options));
    out.push_back(std::move(mode));
  }
  return out;
}

trajectory::SegmentError maxSegmentError(const trajectory::ModeSegmentErrors& errors) {
  trajectory::SegmentError m;
  for (const auto& s : errors.segments) m.position = std::max(m.position, s.position), m.velocity = std::max(m.velocity, s.velocity);
  return m;
}

int worstSegment(const trajectory::ModeSegmentErrors& errors) {
  int worst = -1;
  double most = -1.0;
  for (size_t k = 0; k < errors.segments.size(); ++k) {
    const double e = std::max(errors.segments[k].position, errors.segments[k].velocity);
    if (e > most) most = e, worst = static_cast<int>(k);
  }
  return worst;
}

trajectory::SegmentError maxSegmentError(const trajectory::PlanSegmentErrors& errors) {
  trajectory::SegmentError m;
  for (const auto& mode : errors) {
    const trajectory::SegmentError e = maxSegmentError(mode);
    m.position = std::max(m.position, e.position), m.velocity = std::max(m.velocity, e.velocity);
  }
  return m;
}

}  // namespace dircon::transcription
