#include "dircon/initial_guess.h"

#include <ostream>

#include "common/error.h"
#include "common/random.h"

namespace dircon::transcription {

void seedNominalGuess(Transcription& tr, std::uint64_t seed, double input_sigma, std::ostream* log) {
  if (!(input_sigma >= 0.0) || !std::isfinite(input_sigma))
    throw ArgumentError("seedNominalGuess: input_sigma must be finite and >= 0, got " + std::to_string(input_sigma));
  if (log) *log << "initial guess seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  Problem& p = tr.problem();
  auto set = [&](int i, double value) {  // inside the bounds; pinned variables stay
    const double lo = p.variableLower()(i), hi = p.variableUpper()(i);
    if (lo == hi) return;
    p.setInitialGuess(i, std::min(std::max(value, lo), hi));
  };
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

}  // namespace dircon::transcription
