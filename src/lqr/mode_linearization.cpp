#include "lqr/mode_linearization.h"

#include <sstream>

#include "common/error.h"

namespace dircon::lqr {

ModeLinearization::ModeLinearization(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                                     const Eigen::VectorXd& q_nominal, double fdot_step)
    : model_((plan.checkModel("ModeLinearization", model), model)), mode_(plan.mode(mode)),
      set_(multibody::makeConstraintSet(model, mode_.contacts)),
      pinned_(multibody::pinIndependentRows(
          model, set_, q_nominal.size() > 0 ? q_nominal : Eigen::VectorXd(mode_.state.value(mode_.startTime()).head(model.nq())))),
      delta_(fdot_step), ws_(model) {
  if (!(fdot_step > 0.0)) throw ArgumentError("ModeLinearization: argument 'fdot_step' must be positive");
}

void ModeLinearization::manifoldOnPiece(Eigen::Index piece, double t, Eigen::MatrixXd& F) {
  const Eigen::VectorXd x = mode_.state.pieceValue(piece, t);
  const int n = model_.nq();
  multibody::manifoldLinearization(model_, ws_.d, set_, pinned_, x.head(n), x.tail(n), F);
}

void ModeLinearization::manifold(double t, Eigen::MatrixXd& F, Eigen::MatrixXd* Fdot) {
  const Eigen::Index i = mode_.state.intervalAt(t);
  manifoldOnPiece(i, t, F);
  if (!Fdot) return;
  Eigen::MatrixXd Fp1, Fm1, Fp2, Fm2;
  manifoldOnPiece(i, t + delta_, Fp1);
  manifoldOnPiece(i, t - delta_, Fm1);
  manifoldOnPiece(i, t + 2 * delta_, Fp2);
  manifoldOnPiece(i, t - 2 * delta_, Fm2);
  *Fdot = (8.0 * (Fp1 - Fm1) - (Fp2 - Fm2)) / (12.0 * delta_);
}

void ModeLinearization::evaluate(double t, PlanPoint& out) {
  out.x = mode_.state.value(t);
  out.u = mode_.input.value(t);
  const int n = model_.nq();
  multibody::linearizeConstrainedDynamics(model_, ws_, set_, pinned_, out.x.head(n), out.x.tail(n), out.u, lin_);
  out.A = lin_.A;
  out.B = lin_.B;
  manifold(t, out.F, &out.Fdot);
}

}  // namespace dircon::lqr
