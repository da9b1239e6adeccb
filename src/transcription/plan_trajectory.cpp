#include "transcription/plan_trajectory.h"

#include "common/check.h"
#include "multibody/dynamics.h"

namespace dircon::transcription {

trajectory::Trajectory planTrajectory(const Transcription& tr, const Eigen::VectorXd& z) {
  checkSize("planTrajectory", "z", z.size(), tr.problem().numVariables());
  const multibody::Model& model = tr.model();
  const int n = model.nv();
  const bool collocation = tr.method() != Method::kBackwardEuler;
  multibody::Data<double> data(model);
  std::vector<trajectory::Mode> modes;
  double t0 = 0.0;
  for (int j = 0; j < tr.numModes(); ++j) {
    const ModeLayout& L = tr.layout(j);
    const ModeTrajectory T = tr.extract(j, z);
    const int K = L.K, per = collocation ? 2 : 1, M = per * (K - 1) + 1;
    Eigen::MatrixXd xdot(2 * n, K);
    for (int k = 0; k < K; ++k) {
      xdot.col(k).head(n) = T.x.col(k).tail(n);
      xdot.col(k).tail(n) = multibody::forwardDynamics(model, data, L.set, T.x.col(k).head(n), T.x.col(k).tail(n),
                                                       T.u.col(k), T.lambda.col(k));
    }
    Eigen::VectorXd times(M);
    Eigen::MatrixXd X(2 * n, M), Xdot(2 * n, M), Lam(L.d, M);
    for (int k = 0; k < K; ++k) {
      const int i = per * k;
      times(i) = t0 + T.t(k);
      X.col(i) = T.x.col(k);
      Xdot.col(i) = xdot.col(k);
      Lam.col(i) = T.lambda.col(k);
      if (!collocation || k + 1 == K) continue;
      Eigen::VectorXd xc, xdc;
      hermiteMidpoint<double>(T.x.col(k), xdot.col(k), T.x.col(k + 1), xdot.col(k + 1), T.h, xc, xdc);
      times(i + 1) = t0 + T.t(k) + 0.5 * T.h;
      X.col(i + 1) = xc;
      Xdot.col(i + 1) = xdc;
      Lam.col(i + 1) = T.lambda_c.col(k);
    }
    trajectory::Mode mode{tr.modeSpec(j).name,
                          tr.modeSpec(j).contacts,
                          trajectory::CubicHermiteSpline(times, X, Xdot),
                          trajectory::FirstOrderHold(T.t.array() + t0, T.u),
                          trajectory::FirstOrderHold(times, Lam),
                          T.t.array() + t0,
                          j > 0 ? tr.impulse(j - 1, z) : Eigen::VectorXd()};
    modes.push_back(std::move(mode));
    t0 += T.t(K - 1);
  }
  return trajectory::Trajectory(model.name, model.nq(), model.nu(), std::move(modes));
}

}  // namespace dircon::transcription
