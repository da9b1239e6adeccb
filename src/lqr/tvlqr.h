#pragma once
// Equality-constrained time-varying LQR along one mode of a plan (paper
// §III-B, eqs. 17–23), integrated backward with SUNDIALS CVODE.
//
// Linearisation (mode_linearization.h): x̃ = x − x₀(t), ũ = u − u₀(t),
//   d/dt x̃ = A(t) x̃ + B(t) ũ    (eq. 18),   F(t) x̃ = 0   (eq. 23, 2r rows).
// Locally minimal coordinates y = P x̃ (p = 2n − 2r), P(t) an orthonormal
// basis of null F(t) (eqs. 19–20: PPᵀ = I, PFᵀ = 0), transported by the
// minimal solution of eq. (21):
//   Ṗ = −P Ḟᵀ (F Fᵀ)⁻¹ F,
// which satisfies ṖFᵀ + PḞᵀ = 0 and ṖPᵀ = 0 (since FPᵀ = 0), from an
// orthonormal basis of null F(T) (the last rows of the QR factor of Fᵀ).
// Reduced dynamics (eq. 22): ẏ = Ā y + B̄ ũ, Ā = ṖPᵀ + PAPᵀ, B̄ = PB.
// Reduced Riccati equation, backward from S_y(T) = P Q_f Pᵀ:
//   −Ṡ_y = ĀᵀS_y + S_yĀ − S_y B̄ R⁻¹ B̄ᵀ S_y + P Q Pᵀ,
// and back in the full coordinates S = PᵀS_yP (2n x 2n), the gain
// K = R⁻¹ BᵀS (= R⁻¹B̄ᵀS_yP), u = u₀ − K x̃, cost-to-go V = x̃ᵀ S x̃ for x̃ in
// null F.
//
// Integration: P and S_y together, one CVODE state [vec P; vec S_y]
// (p·2n + p²), Adams–Moulton with fixed-point iteration (no Jacobian;
// the Riccati equation of these systems is not stiff at the paper's
// weights), rtol/atol of TvlqrOptions. The plan's ẍ₀ and u̇₀ jump at the
// spline breakpoints, so CVODE stops at every breakpoint (CVodeSetStopTime)
// and restarts there (CVodeReInit); the right-hand side of interval i is
// always evaluated on interval i's cubic, also at its ends. At each restart
// the drift of P,
// e = max(‖PPᵀ − I‖_F, ‖PFᵀ‖_F / ‖F‖_F), is measured; above
// TvlqrOptions::orthonormality_tolerance, P is projected onto null F and
// orthonormalised (P ← (P̂P̂ᵀ)^(−1/2) P̂, P̂ = P(I − F⁺F), the nearest
// orthonormal rows) and S_y re-expressed in the new basis
// (S_y ← P_new P_oldᵀ S_y P_old P_newᵀ, so S is unchanged).
//
// Samples and S(t), K(t) between them (src/lqr/README.md has the measured
// errors): CVODE runs one step at a time (CV_ONE_STEP) and every step end is
// a sample; so are samples_per_interval equally spaced points per spline
// interval and the output_times, at which CVODE's steps end exactly (stop
// times). Each sample holds S, K and their slopes from the Riccati equation
// itself (Ṡ = ṖᵀS_yP + PᵀṠ_yP + PᵀS_yṖ, K̇ = R⁻¹(ḂᵀS + BᵀṠ), Ḃ by the
// five-point stencil of mode_linearization.h), one-sided at the spline
// breakpoints. S(t) and K(t) are the cubic Hermite interpolants of the
// samples (matrix_hermite.h); inside each CVODE step the sample interval is
// halved until the interpolant at its midpoint agrees with CVODE's dense
// output there (CVodeGetDky, then S and K = R⁻¹BᵀS at that time) to
// sample_tolerance relative, in S and in K. This places samples where S
// changes fast (with Q_f = Q the four-bar's S leaves Q_f in ~1e-7 s).
//
// Every CVODE flag maps to LqrStatus; a failed integration returns a
// solution with ok() false and no samples, whose gain() and costToGo() throw.
#include <string>
#include <vector>

#include "lqr/mode_linearization.h"
#include "lqr/status.h"
#include "lqr/weights.h"

namespace dircon::lqr {

struct TvlqrOptions {
  /// Empty (all sizes 0): LqrWeights::paperPlanar(n, m).
  LqrWeights weights;
  double rtol = 1e-10, atol = 1e-10;  ///< CVODE tolerances on P and S_y
  long max_steps = 100000;            ///< CVODE steps per stretch between breakpoints
  double orthonormality_tolerance = 1e-9;
  int samples_per_interval = 2;       ///< at least this many samples per spline interval (>= 1)
  /// Relative error of S(t) and K(t) at every sample interval's midpoint
  /// (file comment); > 0, +inf for no refinement.
  double sample_tolerance = 1e-8;
  long max_samples = 1000000;         ///< samples per mode; more is a kTooMuchWork failure
  /// Times at which a sample is stored with CVODE's step ending exactly
  /// there (those outside the mode are ignored); finite, at most 1e6.
  std::vector<double> output_times;
  Eigen::VectorXd q_nominal;          ///< where the rows are pinned; empty: the mode's first state
  double fdot_step = 2e-4;            ///< δ of the Ḟ stencil (mode_linearization.h)
};

class TvlqrSolution {
 public:
  LqrStatus status = LqrStatus::kOther;
  std::string message;  ///< empty on success; else the flag, the time and CVODE's message
  bool ok() const { return status == LqrStatus::kSuccess; }

  // Samples, ascending in time (empty unless ok()).
  Eigen::VectorXd times;
  std::vector<Eigen::MatrixXd> S;     ///< 2n x 2n
  std::vector<Eigen::MatrixXd> Sdot;  ///< 2n x 2n, the slope after the sample (at the last one, before it)
  std::vector<Eigen::MatrixXd> K;     ///< m x 2n
  std::vector<Eigen::MatrixXd> Kdot;  ///< m x 2n, as Sdot
  /// The samples at interior spline breakpoints (ascending indices), where
  /// Ṡ and K̇ jump, and the slopes before each of them.
  std::vector<Eigen::Index> breakpoint_samples;
  std::vector<Eigen::MatrixXd> Sdot_before, Kdot_before;
  std::vector<Eigen::MatrixXd> P;     ///< p x 2n
  Eigen::VectorXd orthonormality_error;  ///< ‖PPᵀ − I‖_F at each sample (before any re-orthonormalisation)
  Eigen::VectorXd nullspace_error;       ///< ‖PFᵀ‖_F at each sample
  int reorthonormalizations = 0;
  long steps = 0, rhs_evaluations = 0;

  /// S(t): cubic Hermite through the samples with their Ṡ. Throws LqrFailure
  /// if !ok(), ArgumentError for t outside the samples.
  Eigen::MatrixXd costToGoMatrix(double t) const;
  /// K(t): cubic Hermite through the samples with their K̇. Throws as costToGoMatrix.
  Eigen::MatrixXd gain(double t) const;
  /// x̃ᵀ S(t) x̃. Throws ArgumentError for a wrong size or a non-finite x̃.
  double costToGo(double t, const Eigen::VectorXd& x_err) const;

  /// The largest relative midpoint error (file comment) of the accepted
  /// sample intervals: below sample_tolerance unless an interval reached the
  /// refinement limit (a span of 1e-13 relative or 30 halvings).
  double max_sample_error = 0.0;

 private:
  void requireOk(const char* where) const;
  void checkTime(const char* where, double t) const;
};

/// Solves the constrained TVLQR along mode `mode` of `plan`. Throws
/// ArgumentError (naming the argument) for a plan of another robot, an
/// invalid mode, bad weights or options; a failed integration is returned
/// as a non-ok solution.
TvlqrSolution solveConstrainedTvlqr(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                                    const TvlqrOptions& options = {});

/// The same with the terminal cost x̃ᵀ S_end x̃ at the mode's end in place of
/// Q_f (options.weights.qf_diag is not used): S_y(T) = P(T) S_end P(T)ᵀ, the
/// projection of S_end onto the mode's tangent plane. This is how a hybrid
/// plan's mode starts from the jump update S⁻ = Π̄ᵀS⁺Π̄ (hybrid_tvlqr.h).
/// Throws ArgumentError for an S_end that is not 2n x 2n, not finite or not
/// symmetric (relative 1e-9), and as above.
TvlqrSolution solveConstrainedTvlqr(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                                    const TvlqrOptions& options, const Eigen::MatrixXd& S_end);

}  // namespace dircon::lqr
