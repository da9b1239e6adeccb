#pragma once
// Forward prediction with a transcription (paper §III-A): fix x_0 on the
// manifold and the input at every knot, and let the NLP solve for the rest.
// This turns a transcription into an integrator, so its accuracy can be
// measured against a reference (the convergence-order experiment).
#include <string>
#include <vector>

#include "nlp/ipopt_solver.h"
#include "transcription/manifold_check.h"
#include "transcription/transcription.h"

namespace dircon::transcription {

struct ForwardPredictionOptions {
  Method method = Method::kDircon;
  double baumgarte_rate = 10.0;
  /// Small weight on |λ|² picking the least-norm force where J is
  /// rank-deficient (it does not change the state trajectory).
  double force_regularization = 1e-8;
  /// Initial guess: RK4 of the constrained dynamics with this many substeps
  /// per knot interval (0: x0 at every knot). Only the starting point of
  /// the NLP; the solution does not depend on it.
  int guess_substeps = 8;
  nlp::IpoptOptions ipopt;
  ManifoldCheckOptions check;  ///< the post-solve manifold check (manifold_check.h)
};

struct ForwardPrediction {
  nlp::SolveResult solve;       ///< check nlp::isSuccess(solve.status) before using traj
  ManifoldCheck check;     ///< post-solve manifold check (already folded into solve.status)
  ModeTrajectory traj;     ///< knots t_k = k h, k = 0..N
  ModeLayout layout;
};

/// Predicts N steps of h = T/N from x0 under the inputs U (m x (N+1), one
/// column per knot, first-order hold between them), with the listed contacts
/// held (bilateral) and the model's loops.
ForwardPrediction forwardPredict(const multibody::Model& model, const std::vector<std::string>& contacts,
                                 const Eigen::VectorXd& x0, const Eigen::MatrixXd& U, double T,
                                 const ForwardPredictionOptions& options);

}  // namespace dircon::transcription
