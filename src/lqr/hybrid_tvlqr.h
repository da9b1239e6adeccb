#pragma once
// Equality-constrained TVLQR over a hybrid plan (paper §III-B, eqs. 17–23,
// and its last paragraph): every mode's reduced Riccati equation
// (tvlqr.h) integrated backward, joined at every transition by the jump
// Riccati update through the linearised reset map with its impact-time
// sensitivity (jump_linearization.h):
//
//   last mode M − 1:  S_y(T) = P Q_f Pᵀ at the plan's end T;
//   mode j < M − 1:   S_y(t_s) = P⁻ (Π̄ᵀ S⁺(t_s) Π̄) P⁻ᵀ at its end t_s, with
//                     S⁺(t_s) = S of mode j + 1 at its start and Π̄ the
//                     saltation matrix of the transition j → j + 1,
//
// P⁻ = P(t_s) of mode j (the orthonormal basis of null F, eqs. 19–20), so
// S⁻ is projected onto mode j's tangent plane. The cost (eq. 17) has Q_f
// only at the plan's end; Q and R are the same in every mode.
//
// Time lookup: costToGoMatrix(t), gain(t) use the mode of
// trajectory::Trajectory::modeAt(t) (at a transition time the later mode,
// i.e. S⁺, K⁺); the per-mode solutions, modes[j] (S(t), K(t), P(t) over
// mode j's span, both ends included), give S⁻ and K⁻ at a transition and
// let a controller take S from the next mode when an impact comes early
// (paper §III-C).
#include <vector>

#include "lqr/jump_linearization.h"
#include "lqr/tvlqr.h"

namespace dircon::lqr {

struct HybridTvlqrOptions {
  /// Weights, tolerances and sampling of every mode (tvlqr.h). Its
  /// q_nominal must stay empty: the rows are pinned per mode (below).
  TvlqrOptions tvlqr;
  /// Empty, or one entry per mode: where mode j's rows are pinned (an empty
  /// entry: the mode's first state).
  std::vector<Eigen::VectorXd> q_nominal;
  JumpOptions jump;
};

class HybridTvlqrSolution {
 public:
  LqrStatus status = LqrStatus::kOther;
  /// Empty on success; else the failed mode, its name and its TvlqrSolution::message.
  std::string message;
  bool ok() const { return status == LqrStatus::kSuccess; }

  std::vector<TvlqrSolution> modes;      ///< one per plan mode (empty unless ok())
  std::vector<JumpLinearization> jumps;  ///< jumps[j − 1]: mode j − 1 into mode j
  /// S⁻ = Π̄ᵀ S⁺ Π̄ of each transition before its projection onto the
  /// earlier mode's tangent plane (jumps[j − 1] ↔ S_minus[j − 1]).
  std::vector<Eigen::MatrixXd> S_minus;

  int numModes() const { return static_cast<int>(modes.size()); }
  /// modes[j]; throws LqrFailure if !ok(), ArgumentError for a bad j.
  const TvlqrSolution& mode(int j) const;
  /// The mode whose span holds t (the later one at a transition); throws
  /// LqrFailure if !ok(), ArgumentError for t outside the plan.
  int modeAt(double t) const;
  /// S(t), K(t), x̃ᵀS(t)x̃ of mode modeAt(t) (tvlqr.h). Throw as modeAt and
  /// TvlqrSolution's accessors.
  Eigen::MatrixXd costToGoMatrix(double t) const;
  Eigen::MatrixXd gain(double t) const;
  double costToGo(double t, const Eigen::VectorXd& x_err) const;
  /// S(t), K(t) of mode j with t clamped to mode j's span [t_start, t_end]:
  /// before its start, S⁺ and K⁺ at its start (an early impact, paper
  /// §III-C); after its end, S⁻ and K⁻ at its end (a late one). Throws
  /// LqrFailure if !ok(), ArgumentError for a bad j or a non-finite t.
  Eigen::MatrixXd costToGoMatrix(int j, double t) const;
  Eigen::MatrixXd gain(int j, double t) const;

 private:
  void requireOk(const char* where) const;
  double clampToMode(const char* where, int j, double t) const;
};

/// Solves the constrained TVLQR over every mode of `plan`, from its last mode
/// back, with the jump update at every transition (file comment). A
/// one-mode plan gives solveConstrainedTvlqr(model, plan, 0, options.tvlqr).
/// Throws ArgumentError (naming the argument, the mode or the transition)
/// for a plan of another robot, bad weights or options, a q_nominal list of
/// the wrong length, and every error of linearizeJump (a transition with no
/// guard, a plan for another terrain, a grazing impact, a jump that is not
/// the impact map); all transitions are checked before any integration. A
/// failed integration returns a non-ok solution with the mode's LqrStatus.
HybridTvlqrSolution solveHybridConstrainedTvlqr(const multibody::Model& model, const trajectory::Trajectory& plan,
                                                const HybridTvlqrOptions& options = {});

}  // namespace dircon::lqr
