#pragma once
// A joint PD law around a standing pose with the holding torques as feed
// forward, for simulator tests and benchmarks (the QP controller is in
// src/control, above sim):
//   u_i = u_hold,i - k_p,i (q_i - q_i*) - k_d,i v_i   (actuated joints i),
// with gains scaled by the joint's effective inertia with every other
// coordinate free (the floating base too), m_i = 1 / (H⁻¹)_ii at q*:
// k_p,i = m_i ω², k_d,i = 2 ζ ω m_i. Fixed gains are unstable under a
// sampled (zero-order hold) law on light links: a joint of effective inertia
// m with k_d Δt / m > 2 diverges (biped3d's ankles at k_d = 100 N·m·s/rad and
// 1 kHz, planar_biped's torso with gains scaled by H_ii instead: the input
// grew 5x per sample; src/sim/README.md). u_hold makes q* an equilibrium of
// the held dynamics B u + Jᵀ λ = C(q*, 0) (J the rows of the given standing
// contacts): λ is the least-norm solution of the unactuated (floating-base)
// rows alone, which carry the weight, and u solves the actuated rows.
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
