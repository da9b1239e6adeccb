// The linearisation API (multibody/linearization.h) and its use along a plan
// (lqr/mode_linearization.h): A, B against central differences of the
// constrained dynamics; F (eq. 23) against differences of (φ_r, J_r v);
// ∂(J v)/∂q = J̇; the rows stay pinned; Ḟ against differences in time.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "lqr/mode_linearization.h"
#include "lqr_test_plans.h"
#include "multibody/linearization.h"

using namespace dircon;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

multibody::Model fourBar() { return multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/four_bar/model.yaml"); }

/// A state of the four-bar on its manifold near the home pose.
VectorXd fourBarState(const multibody::Model& model, double crank, double rate) {
  const lqr_testing::Elimination e{model, 0};
  return e.map(crank, rate, model.q_home);
}

}  // namespace

TEST(Linearization, ABAndFMatchCentralDifferences) {
  const multibody::Model model = fourBar();
  const int n = model.nq();
  const auto set = multibody::makeConstraintSet(model, {});
  const multibody::PinnedRows pinned = multibody::pinIndependentRows(model, set, model.q_home);
  ASSERT_EQ(pinned.rank(), 2);
  const VectorXd x = fourBarState(model, 1.2, 0.7);
  const VectorXd u = VectorXd::Constant(1, 0.4);
  multibody::DerivativeWorkspace ws(model);
  multibody::ConstrainedLinearization lin;
  multibody::linearizeConstrainedDynamics(model, ws, set, pinned, x.head(n), x.tail(n), u, lin);
  multibody::Data<double> data(model);
  auto xdot = [&](const VectorXd& xx, const VectorXd& uu) {
    const auto acc = multibody::constrainedForwardDynamics(model, data, set, xx.head(n), xx.tail(n), uu);
    return (VectorXd(2 * n) << xx.tail(n), acc.vdot).finished();
  };
  // (φ_r(q), J_r(q) v) on the pinned rows.
  auto manifold = [&](const VectorXd& xx) {
    VectorXd phi;
    MatrixXd J;
    multibody::forwardKinematics(model, data, xx.head(n));
    multibody::constraintKinematics<double>(model, data, set, &phi, &J, nullptr);
    VectorXd out(2 * pinned.rank());
    for (int i = 0; i < pinned.rank(); ++i) {
      out(i) = phi(pinned.rows[i]);
      out(pinned.rank() + i) = J.row(pinned.rows[i]).dot(xx.tail(n));
    }
    return out;
  };
  const double e = 1e-6;
  MatrixXd A_fd(2 * n, 2 * n), F_fd(2 * pinned.rank(), 2 * n);
  for (int j = 0; j < 2 * n; ++j) {
    VectorXd xp = x, xm = x;
    xp(j) += e;
    xm(j) -= e;
    A_fd.col(j) = (xdot(xp, u) - xdot(xm, u)) / (2 * e);
    F_fd.col(j) = (manifold(xp) - manifold(xm)) / (2 * e);
  }
  const VectorXd B_fd = (xdot(x, u + VectorXd::Constant(1, e)) - xdot(x, u - VectorXd::Constant(1, e))) / (2 * e);
  EXPECT_LT((lin.A - A_fd).norm(), 1e-6 * (1 + A_fd.norm()));
  EXPECT_LT((lin.B.col(0) - B_fd).norm(), 1e-6 * (1 + B_fd.norm()));
  EXPECT_LT((lin.F - F_fd).norm(), 1e-7 * (1 + F_fd.norm()));
  // ∂(J v)/∂q is J̇ as a matrix: (J(q + εv) − J(q − εv)) / 2ε.
  MatrixXd Jp, Jm;
  multibody::forwardKinematics(model, data, VectorXd(x.head(n) + e * x.tail(n)));
  multibody::constraintKinematics<double>(model, data, set, nullptr, &Jp, nullptr);
  multibody::forwardKinematics(model, data, VectorXd(x.head(n) - e * x.tail(n)));
  multibody::constraintKinematics<double>(model, data, set, nullptr, &Jm, nullptr);
  EXPECT_LT((lin.dJv_dq - (Jp - Jm) / (2 * e)).norm(), 1e-7);
  // F is 2r x 2n with full row rank.
  Eigen::FullPivLU<MatrixXd> lu(lin.F);
  EXPECT_EQ(lu.rank(), 2 * pinned.rank());
}

TEST(Linearization, RowsStayPinnedAndRankChangesAreRefused) {
  // The pinned rows are the ones chosen at the nominal pose, at every state.
  const multibody::Model model = fourBar();
  const auto set = multibody::makeConstraintSet(model, {});
  const multibody::PinnedRows pinned = multibody::pinIndependentRows(model, set, model.q_home);
  multibody::Data<double> data(model);
  MatrixXd F1, F2;
  const VectorXd x1 = fourBarState(model, 0.3, 0.0), x2 = fourBarState(model, 2.5, 1.0);
  multibody::manifoldLinearization(model, data, set, pinned, x1.head(3), x1.tail(3), F1);
  multibody::manifoldLinearization(model, data, set, pinned, x2.head(3), x2.tail(3), F2);
  EXPECT_EQ(F1.rows(), 4);
  EXPECT_EQ(F2.rows(), 4);
  multibody::PinnedRows wrong = pinned;
  wrong.d = 5;
  EXPECT_THROW(multibody::manifoldLinearization(model, data, set, wrong, x1.head(3), x1.tail(3), F1), ArgumentError);
  VectorXd q_nan = model.q_home;
  q_nan(1) = std::nan("");
  EXPECT_THROW(multibody::pinIndependentRows(model, set, q_nan), ArgumentError);
  // Pinned with more rows than the rank at the state: refused, naming the rank change.
  multibody::PinnedRows too_many = pinned;
  too_many.rows.push_back(0);
  multibody::DerivativeWorkspace ws(model);
  multibody::ConstrainedLinearization lin;
  try {
    multibody::linearizeConstrainedDynamics(model, ws, set, too_many, x1.head(3), x1.tail(3), VectorXd::Zero(1), lin);
    ADD_FAILURE() << "no ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("rank changed"), std::string::npos) << e.what();
  }
}

TEST(ModeLinearization, FdotMatchesDifferencesInTimeAlongThePlan) {
  const multibody::Model model = fourBar();
  const VectorXd x0 = fourBarState(model, 1.0, 0.0);
  const trajectory::Trajectory plan =
      lqr_testing::idaPlan(model, x0, 1.0, 20, [](double t) { return VectorXd::Constant(1, 2.0 * std::sin(3 * t)); });
  lqr::ModeLinearization lin(model, plan, 0);
  double worst = 0.0, scale = 0.0;
  for (double t : {0.013, 0.26, 0.5 + 0.021, 0.74, 0.987}) {
    MatrixXd F, Fdot, Fp, Fm;
    lin.manifold(t, F, &Fdot);
    const double h = 1e-5;  // inside one spline interval (0.05 long)
    lin.manifold(t + h, Fp);
    lin.manifold(t - h, Fm);
    worst = std::max(worst, (Fdot - (Fp - Fm) / (2 * h)).norm());
    scale = std::max(scale, Fdot.norm());
  }
  EXPECT_GT(scale, 0.1);  // the manifold moves
  EXPECT_LT(worst, 1e-7 * scale);
  // The top-left block of Ḟ is J̇_r = d/dt J_r(q₀(t)) = ∂(J_r v)/∂q with v = q̇₀(t) of the spline.
  const double t = 0.4;
  MatrixXd F, Fdot;
  lin.manifold(t, F, &Fdot);
  const VectorXd x = plan.mode(0).state.value(t), xd = plan.mode(0).state.derivative(t);
  MatrixXd Fq;
  multibody::Data<double> data(model);
  multibody::manifoldLinearization(model, data, lin.set(), lin.pinned(), x.head(3), xd.head(3), Fq);
  EXPECT_LT((Fdot.topLeftCorner(2, 3) - Fq.bottomLeftCorner(2, 3)).norm(), 1e-8 * scale);
  // Plan and model must agree.
  const multibody::Model other = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/acrobot/model.yaml");
  EXPECT_THROW(lqr::ModeLinearization(other, plan, 0), ArgumentError);
  EXPECT_THROW(lqr::ModeLinearization(model, plan, 1), ArgumentError);
}
