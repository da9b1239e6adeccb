#pragma once
// Forward kinematics, point kinematics, centre of mass and energies,
// templated on the scalar (double, or AD for exact derivatives).
#include "common/check.h"
#include "multibody/data.h"

namespace dircon::multibody {

/// Positions of all bodies, joint motion subspaces S_W and body inertias in W.
/// q: nq.
///
/// A revolute joint with unit axis a rotates its child by Rodrigues' formula
/// R_J = I + sin(q) K + (1 − cos q) K², K = [a]x, so R_PB = R_PJ R_J is the
/// constant R_PJ plus two constant matrices scaled by scalars of q, and
/// R_WB = R_WP R_PB. The inertia about the world origin is
/// I_O = R I_cm Rᵀ + m (|c|² 1 − c cᵀ) (symmetric, 6 entries formed).
/// Constants stay double so mixed products cost one multiply per direction.
template <class S, class DerivedQ>
void forwardKinematics(const Model& model, Data<S>& data, const Eigen::MatrixBase<DerivedQ>& q) {
  checkSize("forwardKinematics", "q", q.size(), model.nq());
  data.q = q.template cast<S>();
  const int nb = static_cast<int>(model.bodies.size());
  for (int b = 1; b < nb; ++b) {
    const Body& body = model.bodies[b];
    const int p = body.parent;
    const S& qi = q(b - 1);
    const Mat3<S>& R_WP = data.R_WB[p];
    const Eigen::Vector3d a_P = body.R_PJ * body.axis_J;  // joint axis in the parent frame
    const Vec3<S> a_W = R_WP * a_P;
    data.p_WB[b] = data.p_WB[p] + R_WP * body.p_PJ;
    if (body.joint_type == JointType::kRevolute) {
      using std::cos;
      using std::sin;
      const Eigen::Matrix3d K = skew<double>(body.axis_J);
      const Eigen::Matrix3d RK = body.R_PJ * K, RK2 = RK * K;
      const S s = sin(qi), t = 1.0 - cos(qi);
      Mat3<S> R_PB;
      for (int k = 0; k < 9; ++k) R_PB(k) = body.R_PJ(k) + s * RK(k) + t * RK2(k);
      data.R_WB[b].noalias() = R_WP * R_PB;
      data.S_W[b].template head<3>() = a_W;
      data.S_W[b].template tail<3>() = data.p_WB[b].cross(a_W);
    } else {
      data.R_WB[b].noalias() = R_WP * body.R_PJ;
      data.p_WB[b] += a_W * qi;
      data.S_W[b].template head<3>().setZero();
      data.S_W[b].template tail<3>() = a_W;
    }
    SpatialInertia<S>& I = data.I_W[b];
    const Mat3<S>& R = data.R_WB[b];
    const Vec3<S> c = data.p_WB[b] + R * body.com_B;
    I.m = body.mass;
    I.h = body.mass * c;
    Mat3<S> RI;
    RI.noalias() = R * body.I_Bcm;
    const S c2 = c.squaredNorm();
    for (int i = 0; i < 3; ++i) {
      for (int j = i; j < 3; ++j) {
        S Iij = RI.row(i).dot(R.row(j)) - body.mass * c(i) * c(j);
        if (i == j) Iij += body.mass * c2;
        I.I(i, j) = Iij;
        I.I(j, i) = Iij;
      }
    }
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
  return data.p_WB[C.body] + data.R_WB[C.body] * C.p_BC;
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

/// Centre of mass p_WCm, including the links welded to the world
/// (bodies[0], fixed in W). Needs forwardKinematics(q).
template <class S>
Vec3<S> centerOfMass(const Model& model, const Data<S>& data) {
  const Body& welded = model.bodies[0];
  Vec3<S> h = (welded.mass * welded.com_B).template cast<S>();
  S m(welded.mass);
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

/// Gravitational plus spring potential energy, -Σ m_b gᵀ c_b + ½ Σ k_i (q_i - q_rest,i)²,
/// the sum over every body including the links welded to the world
/// (bodies[0]: a constant). Needs forwardKinematics(q).
template <class S, class DerivedQ>
S potentialEnergy(const Model& model, const Data<S>& data, const Eigen::MatrixBase<DerivedQ>& q) {
  const Body& welded = model.bodies[0];
  S U(-welded.mass * model.gravity_W.dot(welded.com_B));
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

// Specialisations instantiated once, in instantiations_{double,ad}.cpp (instantiations.h).
#include "multibody/scalar.h"
#include "multibody/instantiations.h"
namespace dircon::multibody {
DIRCON_MULTIBODY_KINEMATICS_INSTANTIATIONS(extern, double)
DIRCON_MULTIBODY_KINEMATICS_INSTANTIATIONS(extern, AD)
}  // namespace dircon::multibody
