#pragma once
// The minimum-effort pendulum swing-up of test_two_coordinates.cpp (hanging
// at rest to upright at rest in T = 2 s, cost ∫u² dt) in minimal or maximal
// coordinates, shared with bench/bench_hessian.cpp, which times it with the
// exact and the limited-memory Hessian.
#include "transcription/manifold_check.h"
#include "transcription/transcription.h"
#include "multibody/dynamics.h"
#include "test_systems.h"

namespace dircon::testing {

constexpr double kSwingUpT = 2.0;

struct SwingUp {
  nlp::SolveResult solve;
  transcription::ManifoldCheck check;
  transcription::ModeTrajectory traj;
};

inline Eigen::VectorXd swingUpState(bool maximal, double theta, double theta_dot) {
  if (maximal) return pendulumMaximalState(theta, theta_dot);
  Eigen::VectorXd x(2);
  x << theta, theta_dot;
  return x;
}

/// Ipopt options of the swing-up: tolerances 1e-10, at most 1000 iterations,
/// L-BFGS with 20 pairs. With Ipopt's default memory (6) the maximal-
/// coordinate solves stall at the acceptable level (dual infeasibility
/// ~1e-9); the exact Hessian (hessian_approximation "exact") needs 4x fewer
/// iterations but 3-6x the CPU time: src/transcription/README.md, "Known answer: one swing-up".
inline nlp::IpoptOptions swingUpIpoptOptions() {
  nlp::IpoptOptions io;
  io.tol = 1e-10;
  io.constr_viol_tol = 1e-10;
  io.max_iter = 1000;
  io.limited_memory_max_history = 20;
  return io;
}

/// Solves the swing-up with N segments. The guess is the straight line in θ
/// at constant rate, u = 0, and (maximal coordinates) the least-norm pin
/// force of the constrained dynamics at each guessed knot; or (jump_guess >=
/// 0) hanging up to that knot and upright after it, at rest.
inline SwingUp swingUp(const multibody::Model& model, bool maximal, int N, transcription::Method method,
                       int jump_guess = -1, const nlp::IpoptOptions& io = swingUpIpoptOptions()) {
  namespace tr = transcription;
  constexpr double kPi = 3.14159265358979323846;
  tr::ModeSpec mode;
  mode.name = maximal ? "maximal" : "minimal";
  mode.num_knots = N + 1;
  mode.h = kSwingUpT / N;
  tr::TranscriptionOptions opt;
  opt.method = method;
  tr::Transcription t(model, {mode}, opt);
  t.addEffortCost(Eigen::VectorXd::Ones(1));
  const auto set = multibody::makeConstraintSet(model, {});
  multibody::Data<double> data(model);
  for (int k = 0; k <= N; ++k) {
    const double s = static_cast<double>(k) / N;
    const Eigen::VectorXd x = jump_guess < 0 ? swingUpState(maximal, kPi * s, kPi / kSwingUpT)
                                             : swingUpState(maximal, k <= jump_guess ? 0.0 : kPi, 0.0);
    t.setStateGuess(0, k, x);
    if (maximal) {
      const auto acc =
          multibody::constrainedForwardDynamics(model, data, set, x.head(3), x.tail(3), Eigen::VectorXd::Zero(1));
      t.setForceGuess(0, k, acc.lambda);
    }
  }
  t.fixState(0, 0, swingUpState(maximal, 0.0, 0.0));
  t.fixState(0, N, swingUpState(maximal, kPi, 0.0));
  SwingUp out;
  out.solve = tr::solveAndCheck(t, io, {}, &out.check);
  out.traj = t.extract(0, out.solve.z);
  return out;
}

}  // namespace dircon::testing
