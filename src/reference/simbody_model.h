#pragma once
// An independent Simbody 3.7 build of a dircon::multibody::Model, used to
// cross-validate our kinematics and dynamics (paper §II-A, eqs. 1-5).
//
// Construction. Every body of our model except the floating-base virtual
// bodies becomes a Simbody body with the same body frame B, mass, centre of
// mass com_B and inertia (I_Bcm shifted to the body origin). A revolute
// (prismatic) joint with joint frame (R_PJ, p_PJ) and unit axis a_J becomes a
// MobilizedBody::Pin (Slider) whose inboard frame F = (R_PJ R_JA, p_PJ) and
// outboard frame M = (R_JA, 0), where R_JA is a rotation taking the mobilizer
// axis (z for Pin, x for Slider) onto a_J; then q_sim = q_ours and
// u_sim = v_ours. Floating bases are NOT copied from our virtual chain:
//  - FloatingBase::kPlanar (x, z, pitch about y) is a MobilizedBody::Planar
//    whose F frame has axes (x_F, y_F, z_F) = (e_z, e_x, e_y) in ground, so
//    Simbody's (θ, t_x, t_y) = (pitch, z, x) and u = q̇ is a permutation of ours.
//  - FloatingBase::kSpatial (x, y, z, then roll, pitch, yaw about the body-fixed
//    X, Y, Z axes: R_WB = Rx(roll) Ry(pitch) Rz(yaw)) is a MobilizedBody::Free
//    (quaternion orientation) whose speeds are u = [ω_WB; v_WB], both in ground.
//    With Euler rates ė = (roll, pitch, yaw)˙, ω_WB = E(e) ė where
//    E = NInv_P of Simbody's body-fixed XYZ sequence (Rotation::
//    calcNInvForBodyXYZInParentFrame).
// In general u_sim = N(q) v_ours with N an nv x nv block matrix (identity or
// permutation blocks for joints and the planar base, [0 E; I 0] for the
// spatial base). Hence, with τ_ours = Nᵀ τ_sim (equal power) and
// u̇ = N v̇ + Ṅ v:
//   H_ours = Nᵀ H_sim N,  C_ours = Nᵀ (H_sim Ṅ v + C_sim),
//   J_ours = J_sim N,     J̇v_ours = J_sim Ṅ v + J̇_sim u,
//   v̇ = N⁻¹ (u̇ - Ṅ v),  Jᵀλ_ours = -Nᵀ Gᵀ λ_sim.
// Gravity is Force::Gravity (potential zero at the ground origin, like ours);
// joint springs and dampers are Force::MobilityLinearSpring/Damper on the
// matching Simbody coordinate, so C and the potential include them exactly as
// ours do. A spring or damper on a spatial-base coordinate has no Simbody
// counterpart and is rejected with ArgumentError.
//
// Constraints (paper eqs. 3-5). A contact point C held in place is a
// Constraint::Ball to ground (spatial models) or two Constraint::PointInPlane
// with ground normals e_x and e_z (planar models: only the x and z rows). Loops:
// kPointToWorld like a contact with the anchor; kDistance a Constraint::Rod to
// the anchor; kPointToPoint a Constraint::Ball(b, a). Simbody 3.7's Rod
// constrains |r| - L (r = p_WA - anchor), ours ½(|r|² - L²): the rows differ by
// the factor |r| (λ_ours = λ_rod / |r|, up to sign) and the acceleration-level
// constraints agree only where r·ṙ = 0. Simbody measures a Ball between two
// moving bodies in their lowest common ancestor frame A, so it equals our
// world-frame loop only on the loop manifold (φ = 0, J v = 0). Hence evaluate
// sets with distance or point-to-point loops at assembled states. Simbody's
// sign convention is H u̇ + Gᵀλ_sim = f, ours H v̇ + C = Jᵀλ, so
// λ_ours = -R_GA λ_sim row by row (-λ_sim / |r| for a Rod).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "multibody/constraints.h"
#include "multibody/model.h"

namespace dircon::reference {

/// Constrained accelerations and forces computed by Simbody, in our coordinates.
struct SimbodyConstrainedAccel {
  Eigen::VectorXd vdot;             ///< nv, v̇ = N⁻¹(u̇ - Ṅv)
  Eigen::VectorXd generalized_force;  ///< nv, Jᵀλ = -Nᵀ Gᵀ λ_sim
  /// d = constraintRows(model, set), in our row order and sign. Simbody's
  /// least-squares multipliers: equal to our least-norm λ when J has full
  /// rank (and, for redundant sets, whenever Simbody's rows equal ours).
  Eigen::VectorXd lambda;
};

class SimbodyModel {
 public:
  /// Builds the Simbody system; throws ArgumentError for a model it cannot
  /// represent (see the file comment). Keeps a reference to `model`.
  explicit SimbodyModel(const multibody::Model& model);
  ~SimbodyModel();
  SimbodyModel(const SimbodyModel&) = delete;
  SimbodyModel& operator=(const SimbodyModel&) = delete;

  /// Sets Simbody's state from our (q, v) (nq, nv) and realizes it through
  /// Dynamics. The spatial base's pitch must stay away from ±π/2 (N singular).
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  /// N (nv x nv): u_sim = N v_ours, rows in Simbody's u order.
  const Eigen::MatrixXd& velocityMap() const;
  /// Ṅ v (nv), in Simbody's u order.
  const Eigen::VectorXd& velocityMapDotTimesV() const;

  /// H_ours = Nᵀ H_sim N (nv x nv).
  Eigen::MatrixXd massMatrix() const;
  /// C_ours (nv): Coriolis/centrifugal + gravity - passive spring/damper forces
  /// (H v̇ + C = B u + Jᵀλ). Does not include B u.
  Eigen::VectorXd biasForces() const;
  /// p_WC (3) of a point on one of our bodies.
  Eigen::Vector3d pointPosition(const multibody::PointOnBody& C) const;
  /// J_WC (3 x nv) in our coordinates.
  Eigen::Matrix3Xd pointJacobian(const multibody::PointOnBody& C) const;
  /// J̇_WC v (3) in our coordinates.
  Eigen::Vector3d pointBiasAcceleration(const multibody::PointOnBody& C) const;
  /// ½ uᵀ H_sim u.
  double kineticEnergy() const;
  /// Gravity (zero at the ground origin) plus ½ k (q - q_rest)² springs.
  double potentialEnergy() const;

  /// Constrained forward dynamics (paper eqs. 2, 5) with the set held (loops,
  /// then contacts) at the current state, with input u (nu) applied as the
  /// generalized force τ = B u (Simbody mobility forces f = N⁻ᵀ τ). Contacts
  /// are held wherever they are: only their acceleration matters.
  SimbodyConstrainedAccel constrainedDynamics(const multibody::ConstraintSet& set, const Eigen::VectorXd& u) const;

  /// Integrates the set's constrained dynamics with Simbody's own
  /// integrator (SimTK::RungeKuttaMersonIntegrator at `accuracy`, its
  /// constraint projection at `accuracy`/10) under the constant input u
  /// (nu), from x0 = (q0; v0) at t = 0, and returns our x = (q; v) at each of
  /// `times` (non-decreasing, ≥ 0), nx x nt. Contacts are held on the world
  /// planes through the origin (x = 0, z = 0, y = 0 for spatial models), so
  /// hold only contacts that are there; loops as in constrainedDynamics.
  /// Models with a spatial floating base are refused (ArgumentError: their
  /// quaternion state has no 1:1 map to our Euler angles here). Throws
  /// ArgumentError on bad sizes or non-finite values; a failed Simbody step
  /// propagates its exception (std::exception).
  Eigen::MatrixXd simulate(const multibody::ConstraintSet& set, const Eigen::VectorXd& u, const Eigen::VectorXd& x0,
                           const Eigen::VectorXd& times, double accuracy = 1e-10);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dircon::reference
