#include "multibody/rnea_derivatives.h"

namespace dircon::multibody {
namespace {

/// The 6 x 6 matrix of M ↦ V × M (motion cross product).
Mat6d motionCrossMatrix(const Vec6d& V) {
  Mat6d X = Mat6d::Zero();
  const Eigen::Matrix3d w = skew<double>(V.head<3>());
  X.topLeftCorner<3, 3>() = w;
  X.bottomRightCorner<3, 3>() = w;
  X.bottomLeftCorner<3, 3>() = skew<double>(V.tail<3>());
  return X;
}

/// The 6 x 6 matrix of the spatial inertia: [[I_O, [h]x], [[h]xᵀ, m 1]].
Mat6d inertiaMatrix(const SpatialInertia<double>& I) {
  Mat6d M;
  const Eigen::Matrix3d hx = skew<double>(I.h);
  M.topLeftCorner<3, 3>() = I.I;
  M.topRightCorner<3, 3>() = hx;
  M.bottomLeftCorner<3, 3>() = hx.transpose();
  M.bottomRightCorner<3, 3>() = I.m * Eigen::Matrix3d::Identity();
  return M;
}

/// B = (V×*) I − I (V×) + (h×̄*), h = I V, with V×* = −(V×)ᵀ and
/// (h×̄*) W = W ×* h = [[−[h_n]x, −[h_f]x], [−[h_f]x, 0]] W.
Mat6d bodyB(const SpatialInertia<double>& I, const Vec6d& V) {
  const Mat6d I6 = inertiaMatrix(I);
  const Mat6d X = motionCrossMatrix(V);
  Mat6d B;
  B.noalias() = -X.transpose() * I6;
  B.noalias() -= I6 * X;
  const Vec6d h = I * V;
  const Eigen::Matrix3d hn = skew<double>(h.head<3>()), hf = skew<double>(h.tail<3>());
  B.topLeftCorner<3, 3>() -= hn;
  B.topRightCorner<3, 3>() -= hf;
  B.bottomLeftCorner<3, 3>() -= hf;
  return B;
}

}  // namespace

RneaDerivativeData::RneaDerivativeData(const Model& model)
    : Bc_W(model.bodies.size(), Mat6d::Zero()),
      IcS_W(model.bodies.size(), Vec6d::Zero()),
      BcTS_W(model.bodies.size(), Vec6d::Zero()),
      W_W(model.bodies.size(), Vec6d::Zero()),
      Y_W(model.bodies.size(), Vec6d::Zero()),
      Z_W(model.bodies.size(), Vec6d::Zero()),
      D_W(model.bodies.size(), Vec6d::Zero()),
      E_W(model.bodies.size(), Vec6d::Zero()),
      dtau_dq(model.nv(), model.nq()),
      dtau_dv(model.nv(), model.nv()) {}

void inverseDynamicsDerivativesFromData(const Model& model, const Data<double>& data, RneaDerivativeData& rd) {
  const int nb = static_cast<int>(model.bodies.size());
  const int n = model.nv();
  // Backward pass: Bc_b = Σ_{k⪰b} B_k (virtual bodies contribute nothing).
  for (int b = 1; b < nb; ++b) {
    const SpatialInertia<double>& I = data.I_W[b];
    if (I.m == 0.0 && I.I.isZero(0.0)) rd.Bc_W[b].setZero();
    else rd.Bc_W[b] = bodyB(I, data.V_W[b]);
  }
  for (int b = nb - 1; b >= 1; --b) {
    const int p = model.bodies[b].parent;
    if (p > 0) rd.Bc_W[p] += rd.Bc_W[b];
  }
  // Per joint j: W_j, Y_j, Z_j and the vectors D_j, E_j seen by its ancestors.
  for (int j = 1; j < nb; ++j) {
    const int p = model.bodies[j].parent;
    const Vec6d& S = data.S_W[j];
    const Vec6d& Vp = data.V_W[p];  // V_W[0] = 0
    const Vec6d& Ap = data.A_W[p];  // A_W[0] = −g
    const Mat6d& Bc = rd.Bc_W[j];
    const SpatialInertia<double>& Ic = data.Ic_W[j];
    rd.W_W[j] = crossMotion<double>(S, Vp);
    rd.Y_W[j] = crossMotion<double>(S, Ap) - crossMotion<double>(rd.W_W[j], Vp);
    rd.Z_W[j] = 2.0 * crossMotion<double>(data.V_W[j], S);
    rd.IcS_W[j] = Ic * S;
    rd.BcTS_W[j].noalias() = Bc.transpose() * S;
    rd.D_W[j] = crossForce<double>(S, data.F_W[j]) - Ic * rd.Y_W[j];
    rd.D_W[j].noalias() -= Bc * rd.W_W[j];
    rd.E_W[j] = Ic * rd.Z_W[j];
    rd.E_W[j].noalias() += Bc * S;
  }
  // Pairs on a common path: (i, j) with j ⪯ i, and (j, i) for j ≺ i.
  rd.dtau_dq.setZero(n, n);
  rd.dtau_dv.setZero(n, n);
  for (int i = 1; i < nb; ++i) {
    for (int j = i; j > 0; j = model.bodies[j].parent) {
      rd.dtau_dq(i - 1, j - 1) = -(rd.IcS_W[i].dot(rd.Y_W[j]) + rd.BcTS_W[i].dot(rd.W_W[j]));
      rd.dtau_dv(i - 1, j - 1) = rd.IcS_W[i].dot(rd.Z_W[j]) + rd.BcTS_W[i].dot(data.S_W[j]);
      if (j != i) {
        rd.dtau_dq(j - 1, i - 1) = data.S_W[j].dot(rd.D_W[i]);
        rd.dtau_dv(j - 1, i - 1) = data.S_W[j].dot(rd.E_W[i]);
      }
    }
  }
  // Passive joint forces: −τ_p = K (q − q_rest) + D v.
  rd.dtau_dq.diagonal() += model.stiffness;
  rd.dtau_dv.diagonal() += model.damping;
}

void inverseDynamicsDerivatives(const Model& model, Data<double>& data, RneaDerivativeData& rd,
                                const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
  forwardKinematics(model, data, q, v);
  massMatrix(model, data);
  inverseDynamics(model, data, a);
  inverseDynamicsDerivativesFromData(model, data, rd);
}

}  // namespace dircon::multibody
