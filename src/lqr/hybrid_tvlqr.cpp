#include "lqr/hybrid_tvlqr.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/check.h"
#include "common/error.h"

namespace dircon::lqr {

void HybridTvlqrSolution::requireOk(const char* where) const {
  if (!ok() || modes.empty())
    throw LqrFailure(std::string(where) + ": the hybrid TVLQR integration failed (" + toString(status) +
                     "): " + message + "; it has no gain");
}

const TvlqrSolution& HybridTvlqrSolution::mode(int j) const {
  requireOk("HybridTvlqrSolution::mode");
  if (j < 0 || j >= numModes()) {
    std::ostringstream os;
    os << "HybridTvlqrSolution::mode: argument 'j' = " << j << " is not a mode index (" << numModes() << " modes)";
    throw ArgumentError(os.str());
  }
  return modes[j];
}

int HybridTvlqrSolution::modeAt(double t) const {
  requireOk("HybridTvlqrSolution::modeAt");
  const double t0 = modes.front().times(0), tf = modes.back().times(modes.back().times.size() - 1);
  if (!std::isfinite(t) || t < t0 || t > tf) {
    std::ostringstream os;
    os.precision(17);
    os << "HybridTvlqrSolution::modeAt: argument 't' = " << t << " is outside the plan [" << t0 << ", " << tf << "]";
    throw ArgumentError(os.str());
  }
  for (int j = numModes() - 1; j > 0; --j)
    if (t >= modes[j].times(0)) return j;
  return 0;
}

Eigen::MatrixXd HybridTvlqrSolution::costToGoMatrix(double t) const { return modes[modeAt(t)].costToGoMatrix(t); }
Eigen::MatrixXd HybridTvlqrSolution::gain(double t) const { return modes[modeAt(t)].gain(t); }
double HybridTvlqrSolution::costToGo(double t, const Eigen::VectorXd& x_err) const {
  return modes[modeAt(t)].costToGo(t, x_err);
}

double HybridTvlqrSolution::clampToMode(const char* where, int j, double t) const {
  const TvlqrSolution& m = mode(j);
  if (!std::isfinite(t)) throw ArgumentError(std::string(where) + ": argument 't' is not finite");
  return std::min(std::max(t, m.times(0)), m.times(m.times.size() - 1));
}

Eigen::MatrixXd HybridTvlqrSolution::costToGoMatrix(int j, double t) const {
  return modes[j].costToGoMatrix(clampToMode("HybridTvlqrSolution::costToGoMatrix", j, t));
}

Eigen::MatrixXd HybridTvlqrSolution::gain(int j, double t) const {
  return modes[j].gain(clampToMode("HybridTvlqrSolution::gain", j, t));
}

HybridTvlqrSolution solveHybridConstrainedTvlqr(const multibody::Model& model, const trajectory::Trajectory& plan,
                                                const HybridTvlqrOptions& options) {
  const char* where = "solveHybridConstrainedTvlqr";
  plan.checkModel(where, model);
  const int M = plan.numModes();
  if (options.tvlqr.q_nominal.size() != 0)
    throw ArgumentError(std::string(where) +
                        ": argument 'options.tvlqr.q_nominal' must be empty; give one per mode in options.q_nominal");
  if (!options.q_nominal.empty() && static_cast<int>(options.q_nominal.size()) != M) {
    std::ostringstream os;
    os << where << ": argument 'options.q_nominal' has " << options.q_nominal.size() << " entries, the plan has "
       << M << " modes (give none, or one per mode)";
    throw ArgumentError(os.str());
  }
  HybridTvlqrSolution sol;
  // Every transition first, so bad input is an error before any integration.
  for (int j = 1; j < M; ++j) sol.jumps.push_back(linearizeJump(model, plan, j, options.jump));

  std::vector<TvlqrSolution> modes(M);
  for (int j = M - 1; j >= 0; --j) {
    TvlqrOptions o = options.tvlqr;
    if (!options.q_nominal.empty()) o.q_nominal = options.q_nominal[j];
    if (j == M - 1) {
      modes[j] = solveConstrainedTvlqr(model, plan, j, o);
    } else {
      const JumpLinearization& J = sol.jumps[j];
      const Eigen::MatrixXd& S_plus = modes[j + 1].S.front();  // at the start of mode j + 1
      Eigen::MatrixXd S_minus = J.Pi_bar.transpose() * S_plus * J.Pi_bar;
      S_minus = 0.5 * (S_minus + S_minus.transpose());
      sol.S_minus.insert(sol.S_minus.begin(), S_minus);
      modes[j] = solveConstrainedTvlqr(model, plan, j, o, S_minus);
    }
    if (!modes[j].ok()) {
      HybridTvlqrSolution failed;
      failed.status = modes[j].status;
      std::ostringstream os;
      os << "mode " << j << " '" << plan.mode(j).name << "': " << modes[j].message;
      failed.message = os.str();
      failed.jumps = std::move(sol.jumps);
      return failed;
    }
  }
  sol.modes = std::move(modes);
  sol.status = LqrStatus::kSuccess;
  return sol;
}

}  // namespace dircon::lqr
