#include "lqr/jump_linearization.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/check.h"
#include "common/error.h"
#include "multibody/derivatives.h"
#include "multibody/impact_map.h"

namespace dircon::lqr {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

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

namespace {

/// The contacts a transition adds (an impact) and releases, as indices into
/// model.contacts, with the sets of both modes.
struct ContactChange {
  multibody::ConstraintSet set_pre, set_post;
  std::vector<int> added, released;
};

ContactChange contactChange(const multibody::Model& model, const trajectory::Mode& pre,
                            const trajectory::Mode& post) {
  ContactChange c{multibody::makeConstraintSet(model, pre.contacts), multibody::makeConstraintSet(model, post.contacts),
                  {}, {}};
  const auto has = [](const std::vector<int>& list, int i) { return std::find(list.begin(), list.end(), i) != list.end(); };
  for (int i : c.set_post.contacts)
    if (!has(c.set_pre.contacts, i)) c.added.push_back(i);
  for (int i : c.set_pre.contacts)
    if (!has(c.set_post.contacts, i)) c.released.push_back(i);
  return c;
}

/// Π_x and the jump residual |x⁺ − Δ(x⁻)|∞; throws if the plan's jump is not Δ.
void resetMap(const multibody::Model& model, const ContactChange& change, const JumpOptions& options,
              const std::string& what, JumpLinearization& J) {
  VectorXd x_reset = J.x_minus;
  if (J.kind == TransitionKind::kImpact) multibody::impactMapJacobian(model, change.set_post, J.x_minus, &x_reset, J.Pi_x);
  else J.Pi_x = MatrixXd::Identity(model.nx(), model.nx());
  J.jump_residual = (J.x_plus - x_reset).lpNorm<Eigen::Infinity>();
  if (J.jump_residual <= options.jump_tolerance * std::max(1.0, J.x_minus.lpNorm<Eigen::Infinity>())) return;
  std::ostringstream os;
  os << "linearizeJump: " << what << ": the plan's post-transition state differs from "
     << (J.kind == TransitionKind::kImpact ? "the impact map (eqs. 15-16)" : "its pre-transition state (a release)")
     << " by " << J.jump_residual << " (options.jump_tolerance " << options.jump_tolerance << ")";
  throw ArgumentError(os.str());
}

/// Impact guard: the mean terrain gap of the added contacts and its gradient.
void impactGuard(const multibody::Model& model, const std::vector<int>& added, const JumpOptions& options,
                 const std::string& what, JumpLinearization& J) {
  const int n = model.nq();
  multibody::Data<double> data(model);
  multibody::forwardKinematics(model, data, VectorXd(J.x_minus.head(n)));
  multibody::Mat3X<double> J_WC;
  for (int c : added) {
    const auto& C = model.contacts[c];
    const double gap = options.terrain.gap<double>(multibody::pointPosition(data, C));
    if (!(std::abs(gap) <= options.guard_tolerance)) {
      std::ostringstream os;
      os << "linearizeJump: " << what << ": contact '" << C.name << "' is " << gap << " m from the terrain "
         << options.terrain.describe() << " at the plan's impact (options.guard_tolerance "
         << options.guard_tolerance << "; a plan for another terrain?)";
      throw ArgumentError(os.str());
    }
    multibody::pointJacobian(model, data, C, J_WC);
    J.guard_value += gap / added.size();
    J.guard_gradient.head(n) += J_WC.row(2) / static_cast<double>(added.size());
  }
}

/// Release guard (ReleaseGuard::kNormalForce): the mean normal force of the
/// released contacts in mode j − 1's constrained dynamics, its gradient and
/// its rate through the first-order hold's last slope.
void releaseGuard(const multibody::Model& model, const trajectory::Mode& pre, const ContactChange& change,
                  JumpLinearization& J) {
  const int n = model.nq();
  const int zrow = normalRow(model, "linearizeJump");
  multibody::DerivativeWorkspace ws(model);
  multibody::ConstrainedDynamicsDerivatives d;
  multibody::constrainedForwardDynamicsDerivatives(model, ws, change.set_pre, J.x_minus.head(n), J.x_minus.tail(n),
                                                   J.u_minus, d);
  const Eigen::VectorXd& tk = pre.input.times();
  const Eigen::Index last = tk.size() - 1;
  const VectorXd udot = (pre.input.values().col(last) - pre.input.values().col(last - 1)) / (tk(last) - tk(last - 1));
  const auto& pre_contacts = change.set_pre.contacts;
  for (int c : change.released) {
    const int k = static_cast<int>(std::find(pre_contacts.begin(), pre_contacts.end(), c) - pre_contacts.begin());
    const int row = multibody::contactRowOffset(model, change.set_pre, k) + zrow;
    const double w = 1.0 / change.released.size();
    J.guard_value += w * d.lambda(row);
    J.guard_gradient.head(n) += w * d.dlambda_dq.row(row);
    J.guard_gradient.tail(n) += w * d.dlambda_dv.row(row);
    J.guard_time_derivative += w * d.dlambda_du.row(row).dot(udot);
  }
}

/// The guard's rate along mode j − 1 (throws on a grazing switch or an
/// impact that moves away) and the saltation matrix Π̄.
void saltation(const std::string& what, const JumpOptions& options, JumpLinearization& J) {
  J.guard_rate = J.guard_gradient.dot(J.f_minus) + J.guard_time_derivative;
  const bool grazing = !(std::abs(J.guard_rate) > options.grazing_tolerance);
  if (grazing || (J.kind == TransitionKind::kImpact && J.guard_rate > 0.0)) {
    std::ostringstream os;
    os << "linearizeJump: " << what << ": the guard's rate along mode " << J.from << " is " << J.guard_rate
       << (J.kind == TransitionKind::kImpact ? " m/s (the touching contacts' mean normal velocity)"
                                             : " N/s (the released contacts' mean normal force rate)")
       << (grazing ? ": a grazing switch has no time sensitivity (options.grazing_tolerance " +
                         std::to_string(options.grazing_tolerance) + ")"
                   : ": the contacts move away from the terrain, so this is not an impact");
    if (J.kind == TransitionKind::kRelease) os << "; ReleaseGuard::kTime switches at the planned time";
    throw ArgumentError(os.str());
  }
  J.Pi_bar = J.Pi_x + (J.f_plus - J.Pi_x * J.f_minus) * (J.guard_gradient / J.guard_rate);
}

}  // namespace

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
  const ContactChange change = contactChange(model, pre, post);
  if (change.added.empty() && change.released.empty())
    throw ArgumentError(std::string(where) + ": " + what + " changes no contact, so it has no guard");

  JumpLinearization J;
  J.from = to - 1;
  J.to = to;
  J.kind = change.added.empty() ? TransitionKind::kRelease : TransitionKind::kImpact;
  J.time_sensitivity = !(J.kind == TransitionKind::kRelease && options.release_guard == ReleaseGuard::kTime);
  for (int c : change.added.empty() ? change.released : change.added) J.guard_contacts.push_back(model.contacts[c].name);
  J.t = pre.endTime();
  J.x_minus = pre.state.value(pre.endTime());
  J.x_plus = post.state.value(post.startTime());
  J.u_minus = pre.input.value(pre.endTime());
  J.u_plus = post.input.value(post.startTime());
  resetMap(model, change, options, what, J);
  multibody::Data<double> data(model);
  J.f_minus = stateRate(model, data, change.set_pre, J.x_minus, J.u_minus);
  J.f_plus = stateRate(model, data, change.set_post, J.x_plus, J.u_plus);
  if (!J.time_sensitivity) {
    J.Pi_bar = J.Pi_x;
    return J;
  }
  J.guard_gradient = Eigen::RowVectorXd::Zero(model.nx());
  if (J.kind == TransitionKind::kImpact) impactGuard(model, change.added, options, what, J);
  else releaseGuard(model, pre, change, J);
  saltation(what, options, J);
  return J;
}

}  // namespace dircon::lqr
