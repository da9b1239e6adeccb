#include "transcription/initial_guess.h"

#include <ostream>

#include "common/error.h"
#include "common/random.h"
#include "multibody/constraints.h"
#include "multibody/kinematics.h"

namespace dircon::transcription {

namespace {

void checkSigma(const char* where, double input_sigma) {
  if (!(input_sigma >= 0.0) || !std::isfinite(input_sigma))
    throw ArgumentError(std::string(where) + ": input_sigma must be finite and >= 0, got " +
                        std::to_string(input_sigma));
}

/// Sets a variable's guess inside its bounds; pinned variables stay.
auto boundedSetter(nlp::Problem& p) {
  return [&p](int i, double value) {
    const double lo = p.variableLower()(i), hi = p.variableUpper()(i);
    if (lo == hi) return;
    p.setInitialGuess(i, std::min(std::max(value, lo), hi));
  };
}

}  // namespace

void seedNominalGuess(Transcription& tr, std::uint64_t seed, double input_sigma, std::ostream* log) {
  checkSigma("seedNominalGuess", input_sigma);
  if (log) *log << "initial guess seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  auto set = boundedSetter(tr.problem());
  const multibody::Model& model = tr.model();
  for (int j = 0; j < tr.numModes(); ++j) {
    const ModeLayout& L = tr.layout(j);
    const ModeSpec& s = tr.modeSpec(j);
    const Eigen::VectorXd& q_nom = s.q_nominal.size() ? s.q_nominal : model.q_home;
    for (int k = 0; k < L.K; ++k) {
      for (int i = 0; i < L.n; ++i) {
        set(L.x[k] + i, q_nom(i));
        set(L.x[k] + L.n + i, 0.0);
      }
      for (int i = 0; i < L.m; ++i) set(L.u[k] + i, input_sigma * standardNormal(rng));
      for (int i = 0; i < L.d; ++i) set(L.lambda[k] + i, 0.0);
    }
    for (int k = 0; k + 1 < L.K; ++k)
      for (int i = 0; i < L.numSlack(); ++i) {
        if (L.lambda_c[k] >= 0) set(L.lambda_c[k] + i, 0.0);
        if (L.gamma_c[k] >= 0) set(L.gamma_c[k] + i, 0.0);
      }
  }
  for (int i = 0; i < tr.numJumps(); ++i) {
    const JumpLayout& J = tr.jump(i);
    if (J.impulse < 0) continue;
    for (int r = 0; r < tr.layout(J.to).d; ++r) set(J.impulse + r, 0.0);
  }
}

void seedKeyframeGuess(Transcription& tr, std::uint64_t seed, double input_sigma, std::ostream* log) {
  seedNominalGuess(tr, seed, input_sigma, log);
  if (log) *log << "initial guess states: key frames at the nominal poses, smoothstep between\n";
  auto set = boundedSetter(tr.problem());
  const Eigen::VectorXd& q_home = tr.model().q_home;
  auto nominal = [&](int j) -> const Eigen::VectorXd& {
    const ModeSpec& s = tr.modeSpec(std::min(j, tr.numModes() - 1));
    return s.q_nominal.size() ? s.q_nominal : q_home;
  };
  for (int j = 0; j < tr.numModes(); ++j) {
    const ModeLayout& L = tr.layout(j);
    const Eigen::VectorXd dq = nominal(j + 1) - nominal(j);
    const double T = (L.K - 1) * tr.modeSpec(j).h;
    for (int k = 0; k < L.K; ++k) {
      const double tau = L.K > 1 ? static_cast<double>(k) / (L.K - 1) : 0.0;
      const double s = tau * tau * (3.0 - 2.0 * tau), ds = 6.0 * tau * (1.0 - tau);
      for (int i = 0; i < L.n; ++i) {
        set(L.x[k] + i, nominal(j)(i) + s * dq(i));
        set(L.x[k] + L.n + i, T > 0.0 ? ds * dq(i) / T : 0.0);
      }
    }
  }
}

void seedFromPlan(Transcription& tr, const trajectory::Trajectory& plan, std::uint64_t seed, double input_sigma,
                  std::ostream* log) {
  checkSigma("seedFromPlan", input_sigma);
  const multibody::Model& model = tr.model();
  plan.checkModel("seedFromPlan", model);
  if (plan.numModes() != tr.numModes())
    throw ArgumentError("seedFromPlan: the plan has " + std::to_string(plan.numModes()) + " modes, the transcription " +
                        std::to_string(tr.numModes()));
  for (int j = 0; j < tr.numModes(); ++j) {
    const trajectory::Mode& pm = plan.mode(j);
    if (pm.name != tr.modeSpec(j).name || pm.force.nu() != tr.layout(j).d)
      throw ArgumentError("seedFromPlan: mode " + std::to_string(j) + " is '" + pm.name + "' with " +
                          std::to_string(pm.force.nu()) + " force rows in the plan, '" + tr.modeSpec(j).name +
                          "' with " + std::to_string(tr.layout(j).d) + " in the transcription");
  }
  if (log) *log << "initial guess from a plan, input noise seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  nlp::Problem& p = tr.problem();
  auto set = boundedSetter(p);
  multibody::Data<double> data(model);
  for (int j = 0; j < tr.numModes(); ++j) {
    const ModeLayout& L = tr.layout(j);
    const trajectory::Mode& pm = plan.mode(j);
    const double h = (pm.endTime() - pm.startTime()) / (L.K - 1);
    for (int k = 0; k < L.K; ++k) {
      const double t = k + 1 == L.K ? pm.endTime() : pm.startTime() + k * h;
      const Eigen::VectorXd x = pm.state.value(t), u = pm.input.value(t), lambda = pm.force.value(t);
      for (int i = 0; i < 2 * L.n; ++i) set(L.x[k] + i, x(i));
      for (int i = 0; i < L.m; ++i) set(L.u[k] + i, u(i) + input_sigma * standardNormal(rng));
      tr.setForceGuess(j, k, lambda);  // λ_k and λ̄_k at x_k (then clipped below)
      for (int i = 0; i < L.d; ++i) set(L.lambda[k] + i, lambda(i));
    }
    for (int k = 0; k + 1 < L.K; ++k)
      for (int i = 0; i < L.numSlack(); ++i) {
        if (L.lambda_c[k] >= 0) set(L.lambda_c[k] + i, p.initialGuess()(L.lambda_c[k] + i));
        if (L.gamma_c[k] >= 0) set(L.gamma_c[k] + i, 0.0);
      }
    if (L.h >= 0) set(L.h, h);
    if (L.num_anchors > 0) {  // φ_row(q_0) − anchor = 0 at the mode's first knot
      multibody::forwardKinematics(model, data, Eigen::VectorXd(pm.state.value(pm.startTime()).head(L.n)));
      Eigen::VectorXd phi;
      multibody::constraintKinematics<double>(model, data, L.set, &phi, nullptr, nullptr);
      for (const RowTarget& target : L.targets)
        if (target.anchor >= 0) set(L.anchor_vars[target.anchor], phi(target.row));
    }
  }
  for (int i = 0; i < tr.numJumps(); ++i) {
    const JumpLayout& J = tr.jump(i);
    const Eigen::VectorXd& impulse = plan.mode(J.to).impulse;
    if (J.impulse < 0 || impulse.size() != tr.layout(J.to).d) continue;
    for (int r = 0; r < impulse.size(); ++r) set(J.impulse + r, impulse(r));
  }
}

}  // namespace dircon::transcription
