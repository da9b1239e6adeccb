#pragma once
// LQR weights (paper eq. 17): x̃(T)ᵀQ_f x̃(T) + ∫ x̃ᵀQx̃ + ũᵀRũ dt.
#include <Eigen/Core>

namespace dircon::lqr {

struct LqrWeights {
  Eigen::VectorXd q_diag;   ///< diagonal of Q (2n): positions then velocities
  Eigen::VectorXd r_diag;   ///< diagonal of R (m), every entry > 0
  Eigen::VectorXd qf_diag;  ///< diagonal of Q_f (2n)

  /// Q = diag(position_weight · 1_n, velocity_weight · 1_n), R = input_weight · I_m, Q_f = Q.
  static LqrWeights uniform(int n, int m, double position_weight, double velocity_weight, double input_weight);
  /// The paper's weights for the planar robots (§IV): 100 / 1 and R = 0.01 I.
  static LqrWeights paperPlanar(int n, int m) { return uniform(n, m, 100.0, 1.0, 0.01); }
  /// The paper's weights for the 3D biped: 200 / 1.5 and R = 0.01 I.
  static LqrWeights paperBiped3d(int n, int m) { return uniform(n, m, 200.0, 1.5, 0.01); }

  /// Throws ArgumentError naming the field for a wrong size (nx, nu), a
  /// non-finite or negative entry of Q or Q_f, or an entry of R that is not > 0.
  void check(const char* where, int nx, int nu) const;
};

}  // namespace dircon::lqr
