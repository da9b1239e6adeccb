#pragma once
// A joint PD law around a standing pose with the holding torques as feed
// forward, for simulator tests and benchmarks (the QP controller is in
// src/control, above sim):
//   u_i = u_hold,i - k_p,i (q_i - q_i*) - k_d,i v_i   (actuated joints i),
// with gains scaled by the joint's own inertia, the diagonal H_ii(q*) of the
// mass matrix: k_p,i = H_ii ω², k_d,i = 2 ζ ω H_ii. Uniform gains are unstable
// under a sampled (zero-order hold) law on light links: a joint of inertia I
// with k_d Δt / I > 2 diverges (biped3d's ankles, I ≈ 0.01 kg m², at
// k_d = 100 N·m·s/rad and 1 kHz: k_d Δt / I ≈ 10; src/sim/README.md). u_hold is the least-squares solution of
//   B u + Jᵀ λ = C(q*, 0)
// over (u, λ) with J the rows of the given standing contacts (the
// minimum-norm (u, λ) when the contacts are redundant), so the pose is an
// equilibrium of the held dynamics.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "multibody/model.h"

namespace dircon::sim {

struct StandingPdGains {
  double omega = 40.0;  ///< rad/s, natural frequency of each joint on its own inertia
  double zeta = 1.0;    ///< damping ratio
};

class StandingPd {
 public:
  /// Throws ArgumentError on a wrong-size or non-finite q_star, an unknown
  /// contact name or gains that are not positive and finite.
  StandingPd(const multibody::Model& model, const Eigen::VectorXd& q_star,
             const std::vector<std::string>& standing_contacts, const StandingPdGains& gains = {});

  /// u(x), x = (q, v).
  Eigen::VectorXd operator()(double t, const Eigen::VectorXd& x) const;

  const Eigen::VectorXd& holdingTorques() const { return u_hold_; }

 private:
  Eigen::VectorXd q_star_, u_hold_, kp_, kd_;
  std::vector<int> joints_;  ///< q index of each input
  int nq_ = 0;
};

}  // namespace dircon::sim
