#include "lqr/jump_linearization.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/check.h"
#include "common/error.h"
#include "multibody/derivatives.h"
#include "multibody/jacobian.h"

namespace dircon::lqr {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using multibody::AD;
using multibody::VecX;

/// Δ(x) = (q, Π(q) v) of a set, for multibody::autodiffJacobian.
struct ResetMap {
  const multibody::Model& model;
  const multibody::ConstraintSet& set;
  multibody::Data<AD>& data;
  void operator()(const VecX<AD>& x, VecX<AD>& out) const {
    const int n = model.nq();
    out.resize(2 * n);
    out.head(n) = x.head(n);
    out.tail(n) = impactVelocity<AD>(model, data, set, x.head(n), x.tail(n));
  }
};

/// ẋ = (v, v̇) of the constrained dynamics of `set` at (x, u).
VectorXd stateRate(const multibody::Model& model, multibody::Data<double>& data, const multibody::ConstraintSet& set,
                   const VectorXd& x, const VectorXd& u) {
  const int n = model.nq();
  const auto acc = multibody::constrainedForwardDynamics(model, data, set, x.head(n), x.tail(n), u);
  VectorXd f(2 * n);
  f << x.tail(n), acc.vdot;
  return f;
}

/// Row of a contact's world-z axis among its pointDim() rows.
int normalRow(const multibody::Model& model, const char* where) {
  const auto& axes = model.constraint_axes;
  const auto it = std::find(axes.begin(), axes.end(), 2);
  if (it == axes.end()) {
    throw ArgumentError(std::string(where) + ": model '" + model.name +
                        "' has no world-z constraint axis, so its contacts have no normal row for a guard");
  }
  return static_cast<int>(it - axes.begin());
}

std::string describeTransition(const trajectory::Trajectory& plan, int to) {
  std::ostringstream os;
  os << "the transition from mode " << to - 1 << " '" << plan.mode(to - 1).name << "' into mode " << to << " '"
     << plan.mode(to).name << "'";
  return os.str();
}

}  // namespace

void JumpOptions::check(const char* where) const {
  auto positive = [&](const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      std::ostringstream os;
      os << where << ": argument 'options." << name << "' = " << value << " must be positive and finite";
      throw ArgumentError(os.str());
    }
  };
  positive("guard_tolerance", guard_tolerance);
  positive("jump_tolerance", jump_tolerance);
  positive("grazing_tolerance", grazing_tolerance);
  if (!std::isfinite(terrain.z0) || !std::isfinite(terrain.step_x) || !std::isfinite(terrain.step_height))
    throw ArgumentError(std::string(where) + ": argument 'options.terrain' is not finite: " + terrain.describe());
}

JumpLinearization linearizeJump(const multibody::Model& model, const trajectory::Trajectory& plan, int to,
                                const JumpOptions& options) {
  const char* where = "linearizeJump";
  options.check(where);
  plan.checkModel(where, model);
  if (to < 1 || to >= plan.numModes()) {
    std::ostringstream os;
    os << where << ": argument 'to' = " << to << " is not a transition of a plan with " << plan.numModes()
       << " modes (1 ≤ to < numModes)";
    throw ArgumentError(os.str());
  }
  const trajectory::Mode &pre = plan.mode(to - 1), &post = plan.mode(to);
  const std::string what = describeTransition(plan, to);
  const auto set_pre = multibody::makeConstraintSet(model, pre.contacts);
  const auto set_post = multibody::makeConstraintSet(model, post.contacts);
  std::vector<int> added, released;  // contact indices into model.contacts
  for (int c : set_post.contacts)
    if (std::find(set_pre.contacts.begin(), set_pre.contacts.end(), c) == set_pre.contacts.end()) added.push_back(c);
  for (int c : set_pre.contacts)
    if (std::find(set_post.contacts.begin(), set_post.contacts.end(), c) == set_post.contacts.end())
      released.push_back(c);
  if (added.empty() && released.empty())
    throw ArgumentError(std::string(where) + ": " + what + " changes no contact, so it has no guard");

  const int n = model.nq(), N2 = model.nx();
  JumpLinearization J;
  J.from = to - 1;
  J.to = to;
  J.kind = added.empty() ? TransitionKind::kRelease : TransitionKind::kImpact;
  J.time_sensitivity = !(J.kind == TransitionKind::kRelease && options.release_guard == ReleaseGuard::kTime);
  for (int c : added.empty() ? released : added) J.guard_contacts.push_back(model.contacts[c].name);
  J.t = pre.endTime();
  J.x_minus = pre.state.value(pre.endTime());
  J.x_plus = post.state.value(post.startTime());
  J.u_minus = pre.input.value(pre.endTime());
  J.u_plus = post.input.value(post.startTime());

  // Π_x and the jump residual.
  multibody::Data<double> data(model);
  VectorXd x_reset = J.x_minus;
  if (J.kind == TransitionKind::kImpact) {
    multibody::Data<AD> data_ad(model);
    multibody::autodiffJacobian(ResetMap{model, set_post, data_ad}, J.x_minus, &x_reset, J.Pi_x);
  } else {
    J.Pi_x = MatrixXd::Identity(N2, N2);
  }
  J.jump_residual = (J.x_plus - x_reset).lpNorm<Eigen::Infinity>();
  if (!(J.jump_residual <= options.jump_tolerance * std::max(1.0, J.x_minus.lpNorm<Eigen::Infinity>()))) {
    std::ostringstream os;
    os << where << ": " << what << ": the plan's post-transition state differs from "
       << (J.kind == TransitionKind::kImpact ? "the impact map (eqs. 15-16)" : "its pre-transition state (a release)")
       << " by " << J.jump_residual << " (options.jump_tolerance " << options.jump_tolerance << ")";
    throw ArgumentError(os.str());
  }
  J.f_minus = stateRate(model, data, set_pre, J.x_minus, J.u_minus);
  J.f_plus = stateRate(model, data, set_post, J.x_plus, J.u_plus);
  if (!J.time_sensitivity) {
    J.Pi_bar = J.Pi_x;
    return J;
  }

  // The guard: value, gradient, time derivative.
  J.guard_gradient = Eigen::RowVectorXd::Zero(N2);
  if (J.kind == TransitionKind::kImpact) {
    multibody::forwardKinematics(model, data, VectorXd(J.x_minus.head(n)));
    multibody::Mat3X<double> J_WC;
    for (int c : added) {
      const auto& C = model.contacts[c];
      const double gap = options.terrain.gap<double>(multibody::pointPosition(data, C));
      if (!(std::abs(gap) <= options.guard_tolerance)) {
        std::ostringstream os;
        os << where << ": " << what << ": contact '" << C.name << "' is " << gap << " m from the terrain "
           << options.terrain.describe() << " at the plan's impact (options.guard_tolerance "
           << options.guard_tolerance << "; a plan for another terrain?)";
        throw ArgumentError(os.str());
      }
      multibody::pointJacobian(model, data, C, J_WC);
      J.guard_value += gap / added.size();
      J.guard_gradient.head(n) += J_WC.row(2) / static_cast<double>(added.size());
    }
  } else {
    const int zrow = normalRow(model, where);
    multibody::DerivativeWorkspace ws(model);
    multibody::ConstrainedDynamicsDerivatives d;
    multibody::constrainedForwardDynamicsDerivatives(model, ws, set_pre, J.x_minus.head(n), J.x_minus.tail(n),
                                                     J.u_minus, d);
    const Eigen::VectorXd& tk = pre.input.times();
    const Eigen::Index last = tk.size() - 1;
    const VectorXd udot =
        (pre.input.values().col(last) - pre.input.values().col(last - 1)) / (tk(last) - tk(last - 1));
    for (int c : released) {
      const int k = static_cast<int>(std::find(set_pre.contacts.begin(), set_pre.contacts.end(), c) -
                                     set_pre.contacts.begin());
      const int row = multibody::contactRowOffset(model, set_pre, k) + zrow;
      const double w = 1.0 / released.size();
      J.guard_value += w * d.lambda(row);
      J.guard_gradient.head(n) += w * d.dlambda_dq.row(row);
      J.guard_gradient.tail(n) += w * d.dlambda_dv.row(row);
      J.guard_time_derivative += w * d.dlambda_du.row(row).dot(udot);
    }
  }
  J.guard_rate = J.guard_gradient.dot(J.f_minus) + J.guard_time_derivative;
  const bool grazing = !(std::abs(J.guard_rate) > options.grazing_tolerance);
  if (grazing || (J.kind == TransitionKind::kImpact && J.guard_rate > 0.0)) {
    std::ostringstream os;
    os << where << ": " << what << ": the guard's rate along mode " << J.from << " is " << J.guard_rate
       << (J.kind == TransitionKind::kImpact ? " m/s (the touching contacts' mean normal velocity)"
                                             : " N/s (the released contacts' mean normal force rate)")
       << (grazing ? ": a grazing switch has no time sensitivity (options.grazing_tolerance " +
                         std::to_string(options.grazing_tolerance) + ")"
                   : ": the contacts move away from the terrain, so this is not an impact");
    if (J.kind == TransitionKind::kRelease) os << "; ReleaseGuard::kTime switches at the planned time";
    throw ArgumentError(os.str());
  }
  J.Pi_bar = J.Pi_x + (J.f_plus - J.Pi_x * J.f_minus) * (J.guard_gradient / J.guard_rate);
  return J;
}

}  // namespace dircon::lqr
