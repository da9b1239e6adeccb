#include "multibody/constraint_derivatives.h"

#include "common/check.h"

namespace dircon::multibody {
namespace {

using Eigen::MatrixXd;
using Eigen::Matrix3Xd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using Vec6d = Vec6<double>;

/// Velocity at world point p of the twist M: pv(M, p) = M_lin + M_ang × p.
Vector3d pv(const Vec6d& M, const Vector3d& p) { return M.tail<3>() + M.head<3>().cross(p); }

/// Calls point(row, A, B) for every point-type constraint of `set` (B null
/// unless a point-to-point loop) and distance(row, loop) for every distance
/// loop, in the row order of constraintKinematics; joint couplings (linear
/// in q) contribute nothing and are skipped.
template <class OnPoint, class OnDistance>
void forEachConstraint(const Model& model, const ConstraintSet& set, const OnPoint& point,
                       const OnDistance& distance) {
  int row = 0;
  const int pd = model.pointDim();
  if (set.loops) {
    for (const auto& L : model.loops) {
      switch (L.kind) {  // no default: a new kind must be handled here (-Wswitch)
        case LoopConstraint::Kind::kPointToWorld:
          point(row, L.a, nullptr);
          row += pd;
          break;
        case LoopConstraint::Kind::kPointToPoint:
          point(row, L.a, &L.b);
          row += pd;
          break;
        case LoopConstraint::Kind::kDistance:
          distance(row, L);
          row += 1;
          break;
        case LoopConstraint::Kind::kJointCoupling:
          row += 1;  // φ is linear in q: every derivative of J and J̇v is zero
          break;
      }
    }
  }
  for (int c : set.contacts) {
    point(row, model.contacts[c], nullptr);
    row += pd;
  }
}

/// out += ∂(J_Cᵀ f)/∂q for a fixed world force f at C (nv x nq, symmetric).
void addPointForceDerivative(const Model& model, const Data<double>& data, const PointOnBody& C,
                             const Vector3d& f, MatrixXd& out) {
  const Vector3d p = pointPosition(data, C);
  for (int d = C.body; d > 0; d = model.bodies[d].parent) {
    const Vector3d c = pv(data.S_W[d], p).cross(f);
    for (int a = d; a > 0; a = model.bodies[a].parent) {
      const double h = data.S_W[a].head<3>().dot(c);
      out(a - 1, d - 1) += h;
      if (a != d) out(d - 1, a - 1) += h;
    }
  }
}

/// ∂(J_C w)/∂q (3 x nq) for fixed w, given the twists V^w_k of w.
void pointVelocityDerivative(const Model& model, const Data<double>& data, const PointOnBody& C,
                             const std::vector<Vec6d>& Vw, Matrix3Xd& out) {
  out.setZero(3, model.nq());
  const Vector3d p = pointPosition(data, C);
  const Vec6d& Vb = Vw[C.body];
  for (int j = C.body; j > 0; j = model.bodies[j].parent) {
    const Vec6d& S = data.S_W[j];
    const Vec6d& Vp = Vw[model.bodies[j].parent];
    out.col(j - 1) = S.head<3>().cross(pv(Vb - Vp, p)) + Vp.head<3>().cross(pv(S, p));
  }
}

/// Acceleration a_C of C at the a of the last inverseDynamics, and its
/// derivatives ∂a_C/∂q, ∂a_C/∂v (3 x n each).
Vector3d pointAccelerationDerivatives(const Model& model, const Data<double>& data, const PointOnBody& C,
                                      Matrix3Xd& dq, Matrix3Xd& dv) {
  dq.setZero(3, model.nq());
  dv.setZero(3, model.nv());
  const Vector3d p = pointPosition(data, C);
  const Vec6d& Vb = data.V_W[C.body];
  const Vec6d& Ab = data.A_W[C.body];
  const Vector3d w = Vb.head<3>(), wdot = Ab.head<3>();
  const Vector3d pdot = pv(Vb, p);
  for (int j = C.body; j > 0; j = model.bodies[j].parent) {
    const int pj = model.bodies[j].parent;
    const Vec6d& S = data.S_W[j];
    const Vector3d Jj = pv(S, p);
    const Vec6d X = Vb - data.V_W[pj];
    const Vec6d dV = crossMotion<double>(S, X);
    const Vec6d dA = crossMotion<double>(S, Ab - data.A_W[pj]) -
                     crossMotion<double>(crossMotion<double>(S, data.V_W[pj]), X);
    dq.col(j - 1) = pv(dA, p) + wdot.cross(Jj) + dV.head<3>().cross(pdot) + w.cross(pv(dV, p) + w.cross(Jj));
    const Vec6d dAv = crossMotion<double>(S, Vb) + 2.0 * crossMotion<double>(data.V_W[j], S);
    dv.col(j - 1) = pv(dAv, p) + S.head<3>().cross(pdot) + w.cross(Jj);
  }
  return pv(Ab - data.A_W[0], p) + w.cross(pdot);
}

/// Copies the model's constraint-axis rows of a 3 x n block into out at `row`.
void putAxisRows(const Model& model, int row, const Matrix3Xd& block, MatrixXd& out) {
  for (int k = 0; k < model.pointDim(); ++k) out.row(row + k) = block.row(model.constraint_axes[k]);
}

}  // namespace

void constraintForceDerivative(const Model& model, const Data<double>& data, const ConstraintSet& set,
                               const VectorXd& lambda, MatrixXd& out) {
  checkSize("constraintForceDerivative", "lambda", lambda.size(), constraintRows(model, set));
  out.setZero(model.nv(), model.nq());
  Matrix3Xd Ja;
  forEachConstraint(
      model, set,
      [&](int row, const PointOnBody& A, const PointOnBody* B) {
        Vector3d f = Vector3d::Zero();
        for (int k = 0; k < model.pointDim(); ++k) f(model.constraint_axes[k]) = lambda(row + k);
        addPointForceDerivative(model, data, A, f, out);
        if (B) addPointForceDerivative(model, data, *B, -f, out);
      },
      [&](int row, const LoopConstraint& L) {
        // J_rowᵀλ = λ J_Aᵀ r: the point force λ r plus λ J_Aᵀ ∂r/∂q = λ J_Aᵀ J_A.
        const Vector3d r = pointPosition(data, L.a) - L.anchor_W;
        addPointForceDerivative(model, data, L.a, lambda(row) * r, out);
        pointJacobian(model, data, L.a, Ja);
        out.noalias() += lambda(row) * Ja.transpose() * Ja;
      });
}

void constraintVelocityDerivative(const Model& model, const Data<double>& data, const ConstraintSet& set,
                                  const VectorXd& w, MatrixXd& out) {
  checkSize("constraintVelocityDerivative", "w", w.size(), model.nv());
  const int nb = static_cast<int>(model.bodies.size());
  std::vector<Vec6d> Vw(nb, Vec6d::Zero());
  for (int b = 1; b < nb; ++b) Vw[b] = Vw[model.bodies[b].parent] + data.S_W[b] * w(b - 1);
  out.setZero(constraintRows(model, set), model.nq());
  Matrix3Xd dA, dB, Ja;
  forEachConstraint(
      model, set,
      [&](int row, const PointOnBody& A, const PointOnBody* B) {
        pointVelocityDerivative(model, data, A, Vw, dA);
        if (B) {
          pointVelocityDerivative(model, data, *B, Vw, dB);
          dA -= dB;
        }
        putAxisRows(model, row, dA, out);
      },
      [&](int row, const LoopConstraint& L) {
        // ∂(rᵀ J_A w)/∂q = (J_A w)ᵀ J_A + rᵀ ∂(J_A w)/∂q.
        const Vector3d r = pointPosition(data, L.a) - L.anchor_W;
        pointJacobian(model, data, L.a, Ja);
        pointVelocityDerivative(model, data, L.a, Vw, dA);
        out.row(row) = (Ja * w).transpose() * Ja + r.transpose() * dA;
      });
}

void constraintAccelerationDerivatives(const Model& model, const Data<double>& data, const ConstraintSet& set,
                                       MatrixXd& dalpha_dq, MatrixXd& dalpha_dv) {
  const int d = constraintRows(model, set);
  dalpha_dq.setZero(d, model.nq());
  dalpha_dv.setZero(d, model.nv());
  Matrix3Xd dqA, dvA, dqB, dvB, Ja, dpsi;
  forEachConstraint(
      model, set,
      [&](int row, const PointOnBody& A, const PointOnBody* B) {
        pointAccelerationDerivatives(model, data, A, dqA, dvA);
        if (B) {
          pointAccelerationDerivatives(model, data, *B, dqB, dvB);
          dqA -= dqB;
          dvA -= dvB;
        }
        putAxisRows(model, row, dqA, dalpha_dq);
        putAxisRows(model, row, dvA, dalpha_dv);
      },
      [&](int row, const LoopConstraint& L) {
        // α = rᵀ a_A + |ṙ|²:  ∂α/∂q = a_Aᵀ J_A + rᵀ ∂a_A/∂q + 2 ṙᵀ ∂ṙ/∂q,
        //                     ∂α/∂v = rᵀ ∂a_A/∂v + 2 ṙᵀ J_A.
        const Vector3d pa = pointPosition(data, L.a);
        const Vector3d r = pa - L.anchor_W;
        const Vector3d rdot = pv(data.V_W[L.a.body], pa);
        const Vector3d acc = pointAccelerationDerivatives(model, data, L.a, dqA, dvA);
        pointJacobian(model, data, L.a, Ja);
        pointVelocityDerivative(model, data, L.a, data.V_W, dpsi);
        dalpha_dq.row(row) = acc.transpose() * Ja + r.transpose() * dqA + 2.0 * rdot.transpose() * dpsi;
        dalpha_dv.row(row) = r.transpose() * dvA + 2.0 * rdot.transpose() * Ja;
      });
}

}  // namespace dircon::multibody
