// The IDA reference integrator: conservation, known answers, tolerance
// refinement, constraint drift, rank-deficient constraint sets, bad input
// and failure reporting.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <ida/ida.h>
#include <ida/ida_ls.h>

#include "common/error.h"
#include "multibody/dynamics.h"
#include "reference/ida_reference.h"
#include "test_systems.h"

using namespace dircon;
using namespace dircon::reference;
using multibody::ConstraintSet;
using multibody::Model;

namespace {

Eigen::VectorXd linspace(double a, double b, int n) { return Eigen::VectorXd::LinSpaced(n, a, b); }

/// A first-order-hold input with knots every `dt` on [0, T]: u_k = amp sin(2.3 t_k).
FirstOrderHold wavyInput(int nu, double T, double dt, double amp) {
  const int N = static_cast<int>(std::lround(T / dt));
  const Eigen::VectorXd t = linspace(0.0, T, N + 1);
  Eigen::MatrixXd u(nu, N + 1);
  for (int k = 0; k <= N; ++k) u.col(k).setConstant(amp * std::sin(2.3 * t(k)));
  return FirstOrderHold(t, u);
}

FirstOrderHold zeroInput(int nu, double T) { return FirstOrderHold::constant(Eigen::VectorXd::Zero(nu), 0.0, T); }

/// Total energy T + U at state x.
double energy(const Model& model, const Eigen::VectorXd& x) {
  multibody::Data<double> data(model);
  multibody::forwardKinematics(model, data, x.head(model.nq()), x.tail(model.nv()));
  return multibody::kineticEnergy(model, data) + multibody::potentialEnergy(model, data, x.head(model.nq()));
}

IdaOptions withRtol(double rtol) {
  IdaOptions o;
  o.rtol = rtol;
  return o;
}

/// Runs and fails the test (not just the assertion) on a non-ok result.
IdaResult run(const Model& model, const ConstraintSet& set, const FirstOrderHold& u, const Eigen::VectorXd& x0,
              const Eigen::VectorXd& t_out, const IdaOptions& opt = {}) {
  IdaResult r = integrateIda(model, set, u, x0, t_out, opt);
  EXPECT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  return r;
}

double maxAbsDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  EXPECT_EQ(a.rows(), b.rows());
  EXPECT_EQ(a.cols(), b.cols());
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  return (a - b).cwiseAbs().maxCoeff();
}

/// Classical RK4 of the unconstrained pendulum, fixed step h (a divisor of
/// the knot spacing, so no step straddles a kink of u).
Eigen::MatrixXd rk4(const Model& model, const FirstOrderHold& u, const Eigen::VectorXd& x0,
                    const Eigen::VectorXd& t_out, double h) {
  multibody::Data<double> data(model);
  const int n = model.nq();
  const Eigen::VectorXd no_lambda(0);
  auto f = [&](double t, const Eigen::VectorXd& x) {
    Eigen::VectorXd dx(2 * n);
    dx.head(n) = x.tail(n);
    dx.tail(n) = multibody::forwardDynamics(model, data, ConstraintSet{}, x.head(n), x.tail(n), u.value(t),
                                            no_lambda);
    return dx;
  };
  Eigen::MatrixXd out(2 * n, t_out.size());
  Eigen::VectorXd x = x0;
  long step = 0;
  double t = 0.0;
  for (Eigen::Index k = 0; k < t_out.size(); ++k) {
    const long target = std::lround(t_out(k) / h);
    for (; step < target; ++step) {
      t = step * h;
      const double tn = std::min((step + 1) * h, u.endTime());
      const Eigen::VectorXd k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1), k3 = f(t + h / 2, x + h / 2 * k2),
                            k4 = f(tn, x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    out.col(k) = x;
  }
  return out;
}

void report(const std::string& key, double value) {
  std::cout << "[measured] " << key << " = " << value << std::endl;
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

}  // namespace

// (a) Energy conservation with zero input (no damping in either model).
TEST(IdaReference, PendulumConservesEnergy) {
  const Model m = test::pendulum();
  Eigen::VectorXd x0(2);
  x0 << 1.2, 0.3;
  const IdaResult r = run(m, ConstraintSet{}, zeroInput(m.nu(), 4.0), x0, linspace(0, 4, 81));
  const double E0 = energy(m, x0);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < r.t.size(); ++k) worst = std::max(worst, std::abs(energy(m, r.x.col(k)) - E0));
  report("pendulum_energy_rel_error", worst / std::abs(E0));
  EXPECT_LT(worst / std::abs(E0), 1e-9);
}

TEST(IdaReference, FourBarConservesEnergy) {
  const Model m = test::fourBar();
  const Eigen::VectorXd x0 = test::fourBarState(0.6, 0.0);
  const IdaResult r = run(m, ConstraintSet{}, zeroInput(m.nu(), 3.0), x0, linspace(0, 3, 61));
  const double E0 = energy(m, x0);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < r.t.size(); ++k) worst = std::max(worst, std::abs(energy(m, r.x.col(k)) - E0));
  report("four_bar_energy_rel_error", worst / std::abs(E0));
  EXPECT_LT(worst / std::abs(E0), 1e-9);
  // The crank really swings (through zero and back): the test is not vacuous.
  EXPECT_LT(r.x.row(0).minCoeff(), -0.5);
}

// (b) ODE without constraints against a fine explicit RK4, with a
// first-order-hold input whose kinks the integrator must respect.
TEST(IdaReference, PendulumMatchesFineRk4) {
  const Model m = test::pendulum();
  const FirstOrderHold u = wavyInput(m.nu(), 3.0, 0.25, 4.0);
  Eigen::VectorXd x0(2);
  x0 << 0.4, -0.2;
  const Eigen::VectorXd t_out = linspace(0, 3, 31);
  const IdaResult r = run(m, ConstraintSet{}, u, x0, t_out);
  const Eigen::MatrixXd x_rk4 = rk4(m, u, x0, t_out, 2.5e-4);
  const double err = maxAbsDiff(r.x, x_rk4);
  report("pendulum_vs_rk4_max_abs", err);
  EXPECT_LT(err, 1e-9);
  EXPECT_EQ(r.restarts, 11);  // stopped at each of the 11 interior knots
}

// Small-angle known answer: q(t) = q0 cos(ω t), ω² = m g l / (m l² + I).
TEST(IdaReference, PendulumSmallAngleKnownAnswer) {
  const Model m = test::pendulum();
  const double q0 = 1e-4, w = std::sqrt(9.81 / 1.001);
  Eigen::VectorXd x0(2);
  x0 << q0, 0.0;
  const Eigen::VectorXd t_out = linspace(0, 3, 31);
  const IdaResult r = run(m, ConstraintSet{}, zeroInput(m.nu(), 3.0), x0, t_out);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < t_out.size(); ++k)
    worst = std::max(worst, std::abs(r.x(0, k) - q0 * std::cos(w * t_out(k))));
  // Nonlinearity shifts the frequency by q0²/16 relative: |Δq| ≲ q0 ω t q0²/16 ≈ 1e-12.
  EXPECT_LT(worst, 1e-11);
}

// (c) Tolerance refinement on the constrained systems.
TEST(IdaReference, ToleranceRefinementFourBar) {
  const Model m = test::fourBar();
  const FirstOrderHold u = wavyInput(m.nu(), 2.0, 0.2, 3.0);
  const Eigen::VectorXd x0 = test::fourBarState(0.5, -0.4);
  const Eigen::VectorXd t_out = linspace(0, 2, 41);
  const IdaResult coarse = run(m, ConstraintSet{}, u, x0, t_out, withRtol(1e-10));
  const IdaResult fine = run(m, ConstraintSet{}, u, x0, t_out, withRtol(1e-12));
  const double dx = maxAbsDiff(coarse.x, fine.x);
  report("four_bar_rtol1e-10_vs_1e-12_state", dx);
  report("four_bar_rtol1e-10_vs_1e-12_lambda", maxAbsDiff(coarse.lambda, fine.lambda));
  EXPECT_LT(dx, 1e-8);
  EXPECT_LT(maxAbsDiff(coarse.lambda, fine.lambda), 1e-6);
}

TEST(IdaReference, ToleranceRefinementPendulumMaximal) {
  const Model m = test::pendulumMaximal();
  const FirstOrderHold u = wavyInput(m.nu(), 2.0, 0.2, 3.0);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(6);
  x0(2) = 0.8;
  x0(5) = 0.5;
  const Eigen::VectorXd t_out = linspace(0, 2, 41);
  const IdaResult coarse = run(m, ConstraintSet{}, u, x0, t_out, withRtol(1e-10));
  const IdaResult fine = run(m, ConstraintSet{}, u, x0, t_out, withRtol(1e-12));
  const double dx = maxAbsDiff(coarse.x, fine.x);
  report("pendulum_maximal_rtol1e-10_vs_1e-12_state", dx);
  EXPECT_LT(dx, 1e-8);
}

// Maximal coordinates reproduce the minimal-coordinate pendulum, and a
// redundant contact on the pivot (4 rows, rank 2) changes nothing; its
// least-norm force splits the pivot force equally between loop and contact.
TEST(IdaReference, PendulumMaximalMatchesMinimalIncludingRankDeficientSet) {
  const Model minimal = test::pendulum();
  const Model maximal = test::pendulumMaximal();
  const FirstOrderHold u = wavyInput(1, 2.0, 0.25, 3.0);
  const Eigen::VectorXd t_out = linspace(0, 2, 21);
  Eigen::VectorXd x0_min(2), x0_max = Eigen::VectorXd::Zero(6);
  x0_min << 0.8, 0.5;
  x0_max(2) = 0.8;
  x0_max(5) = 0.5;
  const IdaResult r_min = run(minimal, ConstraintSet{}, u, x0_min, t_out);
  const IdaResult r_loop = run(maximal, ConstraintSet{}, u, x0_max, t_out);
  const ConstraintSet redundant = multibody::makeConstraintSet(maximal, {"pivot_contact"});
  const IdaResult r_red = run(maximal, redundant, u, x0_max, t_out);
  ASSERT_TRUE(r_min.ok() && r_loop.ok() && r_red.ok());
  EXPECT_EQ(r_loop.rank, 2);
  EXPECT_EQ(r_red.rank, 2);
  ASSERT_EQ(r_red.lambda.rows(), 4);
  double d_theta = 0, d_omega = 0, d_base = 0, d_red = 0, d_split = 0, d_sum = 0;
  for (Eigen::Index k = 0; k < t_out.size(); ++k) {
    d_theta = std::max(d_theta, std::abs(r_loop.x(2, k) - r_min.x(0, k)));
    d_omega = std::max(d_omega, std::abs(r_loop.x(5, k) - r_min.x(1, k)));
    d_base = std::max({d_base, std::abs(r_loop.x(0, k)), std::abs(r_loop.x(1, k))});
    d_red = std::max(d_red, (r_red.x.col(k) - r_loop.x.col(k)).cwiseAbs().maxCoeff());
    d_split = std::max(d_split, (r_red.lambda.col(k).head(2) - r_red.lambda.col(k).tail(2)).cwiseAbs().maxCoeff());
    d_sum = std::max(d_sum, (r_red.lambda.col(k).head(2) + r_red.lambda.col(k).tail(2) - r_loop.lambda.col(k))
                                .cwiseAbs()
                                .maxCoeff());
  }
  report("pendulum_maximal_vs_minimal_theta", d_theta);
  EXPECT_LT(d_theta, 1e-9);
  EXPECT_LT(d_omega, 1e-9);
  EXPECT_LT(d_base, 1e-10);
  EXPECT_LT(d_red, 1e-9);
  EXPECT_LT(d_split, 1e-8);
  EXPECT_LT(d_sum, 1e-7);
  // The pivot force really is there: it at least carries the weight at t = 0.
  EXPECT_GT(r_loop.lambda.col(0).norm(), 1.0);
}

// (d) Constraint drift stays at round-off level.
TEST(IdaReference, ConstraintDriftStaysTiny) {
  const Model fb = test::fourBar();
  const IdaResult r_fb = run(fb, ConstraintSet{}, wavyInput(1, 3.0, 0.1, 5.0), test::fourBarState(0.3, 1.0),
                             linspace(0, 3, 7));
  report("four_bar_max_phi_drift", r_fb.max_phi_drift);
  report("four_bar_max_Jv_drift", r_fb.max_Jv_drift);
  EXPECT_LT(r_fb.max_phi_drift, 1e-10);
  EXPECT_LT(r_fb.max_Jv_drift, 1e-10);
  EXPECT_GT(r_fb.steps, 100);  // the drift was checked at many internal steps

  const Model pm = test::pendulumMaximal();
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(6);
  x0(2) = -1.0;
  x0(5) = 2.0;
  const ConstraintSet redundant = multibody::makeConstraintSet(pm, {"pivot_contact"});
  const IdaResult r_pm = run(pm, redundant, wavyInput(1, 3.0, 0.1, 5.0), x0, linspace(0, 3, 7));
  report("pendulum_maximal_redundant_max_phi_drift", r_pm.max_phi_drift);
  report("pendulum_maximal_redundant_max_Jv_drift", r_pm.max_Jv_drift);
  EXPECT_LT(r_pm.max_phi_drift, 1e-10);
  EXPECT_LT(r_pm.max_Jv_drift, 1e-10);
}

// Exact AD Jacobian and IDA's difference quotients give the same trajectory.
TEST(IdaReference, AutodiffAndDifferenceQuotientJacobiansAgree) {
  const Model m = test::fourBar();
  const FirstOrderHold u = wavyInput(1, 1.0, 0.25, 3.0);
  const Eigen::VectorXd x0 = test::fourBarState(0.5, 0.0);
  const Eigen::VectorXd t_out = linspace(0, 1, 11);
  IdaOptions ad = withRtol(1e-10), dq = withRtol(1e-10);
  dq.jacobian = IdaJacobian::kDifferenceQuotient;
  const IdaResult r_ad = run(m, ConstraintSet{}, u, x0, t_out, ad);
  const IdaResult r_dq = run(m, ConstraintSet{}, u, x0, t_out, dq);
  EXPECT_LT(maxAbsDiff(r_ad.x, r_dq.x), 1e-8);
}

// (e) An initial state off the manifold is rejected, naming x0.
TEST(IdaReference, RejectsInitialStateOffTheManifold) {
  const Model m = test::fourBar();
  const FirstOrderHold u = zeroInput(1, 1.0);
  const Eigen::VectorXd t_out = linspace(0, 1, 3);
  Eigen::VectorXd bad_q = test::fourBarState(0.5, 0.0);
  bad_q(1) += 1e-3;  // loop open by ~1 mm
  Eigen::VectorXd bad_v = test::fourBarState(0.5, 0.0);
  bad_v(3) = 0.1;  // crank moves, rocker does not
  for (const Eigen::VectorXd& x0 : {bad_q, bad_v}) {
    try {
      integrateIda(m, ConstraintSet{}, u, x0, t_out);
      ADD_FAILURE() << "no ArgumentError for x0 = " << x0.transpose();
    } catch (const ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("'x0'"), std::string::npos) << e.what();
    }
  }
  // Other bad arguments name themselves.
  EXPECT_THROW(integrateIda(m, ConstraintSet{}, u, Eigen::VectorXd::Zero(5), t_out), ArgumentError);
  EXPECT_THROW(integrateIda(m, ConstraintSet{}, u, test::fourBarState(0.5, 0), linspace(0, 2, 3)), ArgumentError);
  EXPECT_THROW(integrateIda(m, ConstraintSet{}, zeroInput(2, 1.0), test::fourBarState(0.5, 0), t_out), ArgumentError);
  IdaOptions negative = withRtol(-1.0);
  EXPECT_THROW(integrateIda(m, ConstraintSet{}, u, test::fourBarState(0.5, 0), t_out, negative), ArgumentError);
}

// (f) Impossible settings come back as a failed status, never as a result.
TEST(IdaReference, ImpossibleSettingsReturnFailureStatus) {
  const Model m = test::fourBar();
  const FirstOrderHold u = wavyInput(1, 2.0, 0.5, 3.0);
  const Eigen::VectorXd x0 = test::fourBarState(0.5, 0.0);
  const Eigen::VectorXd t_out = linspace(0, 2, 5);
  IdaOptions few_steps;
  few_steps.max_steps = 5;
  const IdaResult r = integrateIda(m, ConstraintSet{}, u, x0, t_out, few_steps);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status, IntegratorStatus::kTooMuchWork) << r.message;
  EXPECT_EQ(r.x.size(), 0);
  EXPECT_EQ(r.lambda.size(), 0);
  EXPECT_FALSE(r.message.empty());
  EXPECT_THROW(r.orThrow(), IntegrationError);

  IdaOptions too_tight = withRtol(1e-30);
  const IdaResult r2 = integrateIda(m, ConstraintSet{}, u, x0, t_out, too_tight);
  std::cout << "rtol 1e-30: " << toString(r2.status) << ": " << r2.message << std::endl;
  EXPECT_FALSE(r2.ok());
  EXPECT_EQ(r2.status, IntegratorStatus::kTooMuchAccuracy) << r2.message;
  EXPECT_EQ(r2.x.size(), 0);
}

// Every IDA and IDALS return flag maps to the documented status.
TEST(IdaReference, EveryIdaFlagHasAStatus) {
  using S = IntegratorStatus;
  const std::vector<std::pair<int, S>> ida = {
      {IDA_SUCCESS, S::kSuccess},
      {IDA_TSTOP_RETURN, S::kSuccess},
      {IDA_ROOT_RETURN, S::kOther},
      {IDA_WARNING, S::kOther},
      {IDA_TOO_MUCH_WORK, S::kTooMuchWork},
      {IDA_TOO_MUCH_ACC, S::kTooMuchAccuracy},
      {IDA_ERR_FAIL, S::kErrorTestFailure},
      {IDA_CONV_FAIL, S::kConvergenceFailure},
      {IDA_LINIT_FAIL, S::kLinearSolverFailure},
      {IDA_LSETUP_FAIL, S::kLinearSolverFailure},
      {IDA_LSOLVE_FAIL, S::kLinearSolverFailure},
      {IDA_RES_FAIL, S::kResidualFailure},
      {IDA_REP_RES_ERR, S::kResidualFailure},
      {IDA_RTFUNC_FAIL, S::kOther},
      {IDA_CONSTR_FAIL, S::kOther},
      {IDA_FIRST_RES_FAIL, S::kResidualFailure},
      {IDA_LINESEARCH_FAIL, S::kConvergenceFailure},
      {IDA_NO_RECOVERY, S::kConvergenceFailure},
      {IDA_NLS_INIT_FAIL, S::kConvergenceFailure},
      {IDA_NLS_SETUP_FAIL, S::kConvergenceFailure},
      {IDA_NLS_FAIL, S::kConvergenceFailure},
      {IDA_MEM_NULL, S::kIllegalInput},
      {IDA_MEM_FAIL, S::kOther},
      {IDA_ILL_INPUT, S::kIllegalInput},
      {IDA_NO_MALLOC, S::kIllegalInput},
      {IDA_BAD_EWT, S::kIllegalInput},
      {IDA_BAD_K, S::kIllegalInput},
      {IDA_BAD_T, S::kIllegalInput},
      {IDA_BAD_DKY, S::kIllegalInput},
      {IDA_VECTOROP_ERR, S::kOther},
      {IDA_CONTEXT_ERR, S::kOther},
      {IDA_UNRECOGNIZED_ERROR, S::kOther},
  };
  for (const auto& [flag, status] : ida) EXPECT_EQ(statusFromIdaFlag(flag), status) << "IDA flag " << flag;
  const std::vector<std::pair<int, S>> ls = {
      {IDALS_SUCCESS, S::kSuccess},
      {IDALS_MEM_NULL, S::kIllegalInput},
      {IDALS_LMEM_NULL, S::kIllegalInput},
      {IDALS_ILL_INPUT, S::kIllegalInput},
      {IDALS_MEM_FAIL, S::kOther},
      {IDALS_PMEM_NULL, S::kLinearSolverFailure},
      {IDALS_JACFUNC_UNRECVR, S::kLinearSolverFailure},
      {IDALS_JACFUNC_RECVR, S::kLinearSolverFailure},
      {IDALS_SUNMAT_FAIL, S::kLinearSolverFailure},
      {IDALS_SUNLS_FAIL, S::kLinearSolverFailure},
  };
  for (const auto& [flag, status] : ls) EXPECT_EQ(statusFromIdaLsFlag(flag), status) << "IDALS flag " << flag;
}
