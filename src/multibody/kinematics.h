#pragma once
// Forward kinematics, point kinematics, centre of mass and energies,
// templated on the scalar (double, or AD for exact derivatives).
#include "common/check.h"
#include "multibody/data.h"

namespace dircon::multibody {

/// Positions of all bodies, joint motion subspaces S_W and body inertias in W.
/// q: nq.
template <class S, class DerivedQ>
void forwardKinematics(const Model& model, Data<S>& data, const Eigen::MatrixBase<DerivedQ>& q) {
  checkSize("forwardKinematics", "q", q.size(), model.nq());
  const int nb = static_cast<int>(model.bodies.size());
  for (int b = 1; b < nb; ++b) {
    const Body& body = model.bodies[b];
    const int p = body.parent;
    const S& qi = q(b - 1);
    const Mat3<S> R_WJ = data.R_WB[p] * body.R_PJ.template cast<S>();
    const Vec3<S> a_W = R_WJ * body.axis_J.template cast<S>();
    data.p_WB[b] = data.p_WB[p] + data.R_WB[p] * body.p_PJ.template cast<S>();
    if (body.joint_type == JointType::kRevolute) {
      data.R_WB[b] = R_WJ * axisAngle<S>(body.axis_J, qi);
      data.S_W[b].template head<3>() = a_W;
      data.S_W[b].template tail<3>() = data.p_WB[b].cross(a_W);
    } else {
      data.R_WB[b] = R_WJ;
      data.p_WB[b] += a_W * qi;
      data.S_W[b].template head<3>().setZero();
      data.S_W[b].template tail<3>() = a_W;
    }
    // Inertia about the world origin: I_O = R I_cm R^T - m [c]x^2, h = m c.
    SpatialInertia<S>& I = data.I_W[b];
    I.m = S(body.mass);
    const Vec3<S> c = data.p_WB[b] + data.R_WB[b] * body.com_B.template cast<S>();
    I.h = I.m * c;
    const Mat3<S> cx = skew<S>(c);
    I.I = data.R_WB[b] * body.I_Bcm.template cast<S>() * data.R_WB[b].transpose() - I.m * cx * cx;
  }
}

/// Forward kinematics of positions and velocities: also fills V_W. v: nv.
template <class S, class DerivedQ, class DerivedV>
void forwardKinematics(const Model& model, Data<S>& data, const Eigen::MatrixBase<DerivedQ>& q,
                       const Eigen::MatrixBase<DerivedV>& v) {
  checkSize("forwardKinematics", "v", v.size(), model.nv());
  forwardKinematics(model, data, q);
  const int nb = static_cast<int>(model.bodies.size());
  data.V_W[0].setZero();
  data.Abias_W[0].setZero();
  for (int b = 1; b < nb; ++b) {
    const int p = model.bodies[b].parent;
    data.V_W[b] = data.V_W[p] + data.S_W[b] * v(b - 1);
    // d/dt (S_b) v_b = (V_b x S_b) v_b: the velocity-product acceleration.
    data.cbias_W[b] = crossMotion<S>(data.V_W[b], data.S_W[b]) * v(b - 1);
    data.Abias_W[b] = data.Abias_W[p] + data.cbias_W[b];
  }
}

/// p_WC, the world position of point C = (body, p_BC). Needs forwardKinematics(q).
template <class S>
Vec3<S> pointPosition(const Data<S>& data, const PointOnBody& C) {
  return data.p_WB[C.body] + data.R_WB[C.body] * C.p_BC.template cast<S>();
}

/// J_WC (3 x nv): d p_WC / dt = J_WC v. Needs forwardKinematics(q).
template <class S>
void pointJacobian(const Model& model, const Data<S>& data, const PointOnBody& C, Mat3X<S>& J_WC) {
  J_WC.setZero(3, model.nv());
  const Vec3<S> p = pointPosition(data, C);
  for (int b = C.body; b > 0; b = model.bodies[b].parent) {
    const auto& Sb = data.S_W[b];
    J_WC.col(b - 1) = Sb.template tail<3>() + Sb.template head<3>().cross(p);
  }
}

/// Velocity of a body-fixed point at world position p, from body twist V.
template <class S>
Vec3<S> pointVelocity(const Vec6<S>& V, const Vec3<S>& p) {
  return V.template tail<3>() + V.template head<3>().cross(p);
}

/// J̇_WC v: the acceleration of C when v̇ = 0 (3-vector).
/// Needs forwardKinematics(q, v). With the body's bias acceleration
/// A = sum over its path of (V_j x S_j) v_j (spatial, at the world origin),
/// a body-fixed point accelerates as  p̈ = a_O + ω̇ x p + ω x ṗ.
template <class S>
Vec3<S> pointBiasAcceleration(const Data<S>& data, const PointOnBody& C) {
  const Vec6<S>& A = data.Abias_W[C.body];
  const Vec6<S>& V = data.V_W[C.body];
  const Vec3<S> p = pointPosition(data, C);
  const Vec3<S> pdot = pointVelocity<S>(V, p);
  return A.template tail<3>() + A.template head<3>().cross(p) + V.template head<3>().cross(pdot);
}

/// Centre of mass p_WCm. Needs forwardKinematics(q).
template <class S>
Vec3<S> centerOfMass(const Model& model, const Data<S>& data) {
  Vec3<S> h = Vec3<S>::Zero();
  S m(0.0);
  for (size_t b = 1; b < model.bodies.size(); ++b) {
    h += data.I_W[b].h;
    m += data.I_W[b].m;
  }
  return h / m;
}

/// Kinetic energy ½ Σ V_bᵀ I_b V_b. Needs forwardKinematics(q, v).
template <class S>
S kineticEnergy(const Model& model, const Data<S>& data) {
  S T(0.0);
  for (size_t b = 1; b < model.bodies.size(); ++b) T += 0.5 * data.V_W[b].dot(data.I_W[b] * data.V_W[b]);
  return T;
}

/// Gravitational plus spring potential energy, -Σ m_b gᵀ c_b + ½ Σ k_i (q_i - q_rest,i)².
/// Needs forwardKinematics(q).
template <class S, class DerivedQ>
S potentialEnergy(const Model& model, const Data<S>& data, const Eigen::MatrixBase<DerivedQ>& q) {
  S U(0.0);
  const Vec3<S> g = model.gravity_W.template cast<S>();
  for (size_t b = 1; b < model.bodies.size(); ++b) U -= g.dot(data.I_W[b].h);
  for (int i = 0; i < model.nq(); ++i) {
    if (model.stiffness(i) != 0.0) {
      const S d = q(i) - model.q_rest(i);
      U += 0.5 * model.stiffness(i) * d * d;
    }
  }
  return U;
}

}  // namespace dircon::multibody
