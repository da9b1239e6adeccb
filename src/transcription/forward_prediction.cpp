#include "transcription/forward_prediction.h"

#include "common/error.h"
#include "multibody/dynamics.h"

namespace dircon::transcription {

ForwardPrediction forwardPredict(const multibody::Model& model, const std::vector<std::string>& contacts,
                                 const Eigen::VectorXd& x0, const Eigen::MatrixXd& U, double T,
                                 const ForwardPredictionOptions& o) {
  const int N = static_cast<int>(U.cols()) - 1;
  if (N < 1) throw ArgumentError("forwardPredict: U needs at least two columns (N >= 1 steps)");
  checkSize("forwardPredict", "U (rows)", U.rows(), model.nu());
  checkSize("forwardPredict", "x0", x0.size(), model.nx());
  checkFinite("forwardPredict", "x0", x0);
  if (!(T > 0.0) || !std::isfinite(T)) throw ArgumentError("forwardPredict: horizon T must be positive");
  ModeSpec mode;
  mode.name = "forward";
  mode.contacts = contacts;
  mode.num_knots = N + 1;
  mode.h = T / N;
  mode.unilateral = false;
  mode.q_nominal = x0.head(model.nq());
  // Hold each contact's normal at its initial height (φ targets).
  multibody::Data<double> data(model);
  multibody::forwardKinematics(model, data, x0.head(model.nq()));
  for (const auto& c : contacts) mode.surface_height[c] = multibody::pointPosition(data, model.contacts[model.contactIndex(c)]).z();
  TranscriptionOptions topt;
  topt.method = o.method;
  topt.baumgarte_rate = o.baumgarte_rate;
  topt.joint_limits = false;
  topt.torque_limits = false;
  topt.velocity_limits = false;  // an integrator: no limits of any kind
  topt.inactive_contacts_above_terrain = false;  // an integrator: the given contacts only
  Transcription tr(model, {mode}, topt);
  if (o.force_regularization > 0) tr.addForceRegularization(o.force_regularization);
  const auto set = multibody::makeConstraintSet(model, contacts);
  const int n = model.nv();
  auto xdot = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* lambda) {
    const auto acc = multibody::constrainedForwardDynamics(model, data, set, x.head(n), x.tail(n), u);
    if (lambda) *lambda = acc.lambda;
    Eigen::VectorXd r(2 * n);
    r << x.tail(n), acc.vdot;
    return r;
  };
  // Initial guess: explicit RK4 of the constrained dynamics (or x0 throughout).
  Eigen::VectorXd x = x0, lambda;
  const double h = T / N;
  for (int k = 0; k <= N; ++k) {
    tr.fixInput(0, k, U.col(k));
    tr.setStateGuess(0, k, x);
    xdot(x, U.col(k), &lambda);
    if (lambda.size() > 0) tr.setForceGuess(0, k, lambda);
    if (k == N || o.guess_substeps <= 0) continue;
    const int S = o.guess_substeps;
    for (int j = 0; j < S; ++j) {
      const double dt = h / S;
      auto u = [&](double s) { return Eigen::VectorXd(U.col(k) + (s / h) * (U.col(k + 1) - U.col(k))); };
      const double s0 = j * dt;
      const Eigen::VectorXd k1 = xdot(x, u(s0), nullptr);
      const Eigen::VectorXd k2 = xdot(x + 0.5 * dt * k1, u(s0 + 0.5 * dt), nullptr);
      const Eigen::VectorXd k3 = xdot(x + 0.5 * dt * k2, u(s0 + 0.5 * dt), nullptr);
      const Eigen::VectorXd k4 = xdot(x + dt * k3, u(s0 + dt), nullptr);
      x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    if (!x.allFinite()) x = x0;  // the guess diverged; fall back to x0
  }
  tr.fixState(0, 0, x0);
  ForwardPrediction out;
  nlp::IpoptOptions io = o.ipopt;
  io.bound_relax_factor = 0.0;  // x0 and u are fixed exactly: keep them so
  out.solve = solveAndCheck(tr, io, o.check, &out.check);
  out.layout = tr.layout(0);
  out.traj = tr.extract(0, out.solve.z);
  return out;
}

}  // namespace dircon::transcription
