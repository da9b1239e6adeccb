#include "lqr/mode_linearization.h"

#include <algorithm>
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

template <class F>
Eigen::MatrixXd ModeLinearization::stencil(double t, F&& f) const {
  const Eigen::MatrixXd p1 = f(t + delta_), m1 = f(t - delta_), p2 = f(t + 2 * delta_), m2 = f(t - 2 * delta_);
  return (8.0 * (p1 - m1) - (p2 - m2)) / (12.0 * delta_);
}

void ModeLinearization::manifold(double t, Eigen::MatrixXd& F, Eigen::MatrixXd* Fdot, Eigen::Index piece) {
  const Eigen::Index i = piece >= 0 ? piece : mode_.state.intervalAt(t);
  if (piece >= 0) mode_.state.intervalAt(t);  // t inside the mode, or ArgumentError
  manifoldOnPiece(i, t, F);
  if (!Fdot) return;
  *Fdot = stencil(t, [&](double s) {
    Eigen::MatrixXd Fs;
    manifoldOnPiece(i, s, Fs);
    return Fs;
  });
}

const Eigen::MatrixXd& ModeLinearization::inputMatrixOnPiece(Eigen::Index piece, double t) {
  const Eigen::VectorXd x = mode_.state.pieceValue(piece, t);
  const double tc = std::min(std::max(t, mode_.startTime()), mode_.endTime());
  const int n = model_.nq();
  multibody::linearizeConstrainedDynamics(model_, ws_, set_, pinned_, x.head(n), x.tail(n), mode_.input.value(tc),
                                          lin_);
  return lin_.B;
}

void ModeLinearization::inputMatrixRate(double t, Eigen::Index piece, Eigen::MatrixXd& Bdot) {
  Bdot = stencil(t, [&](double s) { return Eigen::MatrixXd(inputMatrixOnPiece(piece, s)); });
}

void ModeLinearization::evaluate(double t, PlanPoint& out, Eigen::Index piece) {
  const Eigen::Index i = piece >= 0 ? piece : mode_.state.intervalAt(t);
  out.x = mode_.state.pieceValue(i, t);
  out.u = mode_.input.value(t);
  const int n = model_.nq();
  multibody::linearizeConstrainedDynamics(model_, ws_, set_, pinned_, out.x.head(n), out.x.tail(n), out.u, lin_);
  out.A = lin_.A;
  out.B = lin_.B;
  manifold(t, out.F, &out.Fdot, i);
}

}  // namespace dircon::lqr
