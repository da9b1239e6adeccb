// The QP controller of eq. (24) (src/control): with no active inequality its
// input is the TVLQR input; bad input is refused by name; an infeasible QP
// is a reported status without a torque.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "../lqr/lqr_test_plans.h"
#include "standing_plan.h"
#include "common/error.h"
#include "control/qp_controller.h"
#include "lqr/tvlqr.h"
#include "multibody/dynamics.h"

namespace dircon::control {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

multibody::Model robot(const std::string& name) {
  return multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + name + "/model.yaml");
}

/// The four-bar driven along an IDA plan (u = cos 2t, 1 s, 50 intervals) and its TVLQR.
struct FourBarCase {
  multibody::Model model = robot("four_bar");
  lqr_testing::Elimination el{model, 0};
  trajectory::Trajectory plan = lqr_testing::idaPlan(model, el.map(1.0, 0.5, model.q_home), 1.0, 50,
                                                     [](double t) { return VectorXd::Constant(1, std::cos(2 * t)); });
  lqr::LqrWeights weights = lqr::LqrWeights::paperPlanar(3, 1);
  std::vector<lqr::TvlqrSolution> lqr;
  FourBarCase() {
    lqr::TvlqrOptions o;
    o.weights = weights;
    lqr.push_back(lqr::solveConstrainedTvlqr(model, plan, 0, o));
  }
};

const FourBarCase& fourBar() {
  static const FourBarCase c;
  return c;
}

/// ∂v̇/∂u of the constrained dynamics at x (v̇ is affine in u at fixed x).
MatrixXd inputToAcceleration(const multibody::Model& model, const VectorXd& x) {
  multibody::Data<double> data(model);
  const auto set = multibody::makeConstraintSet(model, {});
  const int n = model.nq(), m = model.nu();
  const VectorXd a0 = multibody::constrainedForwardDynamics(model, data, set, x.head(n), x.tail(n), VectorXd::Zero(m)).vdot;
  MatrixXd M(n, m);
  for (int i = 0; i < m; ++i) {
    const VectorXd ui = VectorXd::Unit(m, i);
    M.col(i) = multibody::constrainedForwardDynamics(model, data, set, x.head(n), x.tail(n), ui).vdot - a0;
  }
  return M;
}

TEST(QpController, WithoutActiveInequalityTheInputIsTheTvlqrInput) {
  const FourBarCase& c = fourBar();
  ASSERT_TRUE(c.lqr[0].ok()) << c.lqr[0].message;
  QpController ctl(c.model, c.plan, c.lqr, c.weights);
  const int n = c.model.nq();
  const VectorXd R = c.weights.r_diag;
  const trajectory::Mode& mode = c.plan.mode(0);
  double worst_exact = 0.0;
  // At sample times of the TVLQR (K there is R⁻¹BᵀS exactly, not interpolated).
  for (Eigen::Index i : {Eigen::Index(7), Eigen::Index(40), Eigen::Index(83)}) {
    const double t = c.lqr[0].times(i);
    const VectorXd x0 = mode.state.value(t);
    std::vector<double> gaps;
    for (double eps : {1e-2, 1e-3}) {
      // A state error on the manifold (the loop closed, J v = 0).
      const VectorXd x = c.el.map(x0(0) + eps, x0(n) - 2 * eps, x0.head(n));
      const ControlStep s = ctl.step(t, x);
      ASSERT_TRUE(s.ok()) << s.message;
      EXPECT_EQ(s.plan_mode, 0);
      EXPECT_EQ(s.timing, ImpactTiming::kOnTime);
      EXPECT_LT(s.u.cwiseAbs().maxCoeff(), c.model.torque_limit.minCoeff());  // no active limit
      // Against the stationarity condition of the QP at the actual x: u₀ − R⁻¹ M(x)ᵀ (S x̃)_v.
      const MatrixXd S = c.lqr[0].costToGoMatrix(t);
      const VectorXd u_exact = mode.input.value(t) - R.cwiseInverse().asDiagonal() *
                                                         (inputToAcceleration(c.model, x).transpose() *
                                                          (S.bottomRows(n) * (x - x0)));
      worst_exact = std::max(worst_exact, (s.u - u_exact).cwiseAbs().maxCoeff());
      // Against the TVLQR input u₀ − K x̃ (K from B at x₀): O(|x̃|²) apart.
      const double feedback = (s.u_lqr - mode.input.value(t)).cwiseAbs().maxCoeff();
      const double gap = (s.u - s.u_lqr).cwiseAbs().maxCoeff();
      std::cout << "t = " << t << ", |x~| " << eps << ": |K x~| " << feedback << ", |u_qp - u_lqr| " << gap
                << ", |u_qp - u_exact| " << (s.u - u_exact).cwiseAbs().maxCoeff() << "\n";
      gaps.push_back(gap);
      if (eps == 1e-3) {
        EXPECT_LT(gap, 0.05 * feedback) << "t = " << t;
      }
    }
    // Second order in |x̃| (measured: 100x smaller for a 10x smaller error).
    EXPECT_LT(gaps[1], 0.015 * gaps[0]) << "t = " << t;
  }
  EXPECT_LT(worst_exact, 1e-8);
}

TEST(QpController, OnThePlanTheInputIsThePlannedInput) {
  const FourBarCase& c = fourBar();
  QpController ctl(c.model, c.plan, c.lqr, c.weights);
  for (double t : {0.0, 0.3301, 0.999}) {
    const ControlStep s = ctl.step(t, c.plan.state(t));
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_NEAR(s.u(0), c.plan.input(t)(0), 1e-8) << "t = " << t;
  }
  // Past the plan's end it tracks the final point.
  const ControlStep s = ctl.step(1.5, c.plan.state(1.0));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_DOUBLE_EQ(s.t_eval, 1.0);
  EXPECT_NEAR(s.u(0), c.plan.input(1.0)(0), 1e-8);
}

void expectArgumentError(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    FAIL() << "no error; expected one naming '" << needle << "'";
  } catch (const ArgumentError& e) {
    std::cout << e.what() << "\n";
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(QpController, BadInputIsRefusedByName) {
  const FourBarCase& c = fourBar();
  QpController ctl(c.model, c.plan, c.lqr, c.weights);
  VectorXd x = c.plan.state(0.2);
  x(4) = std::nan("");
  expectArgumentError([&] { ctl.step(0.2, x); }, "argument 'x' has a non-finite entry at index 4");
  expectArgumentError([&] { ctl.step(0.2, VectorXd::Zero(5)); }, "argument 'x' has size 5, expected 6");
  expectArgumentError([&] { ctl.step(-0.1, c.plan.state(0.0)); }, "argument 't'");
  expectArgumentError([&] { ctl.step(std::nan(""), c.plan.state(0.0)); }, "argument 't'");

  QpControllerOptions slow;
  slow.control_rate = 0.5;  // a 2 s period over a 1 s mode
  expectArgumentError([&] { QpController(c.model, c.plan, c.lqr, c.weights, slow); }, "the plan cannot support it");
  QpControllerOptions bad;
  bad.control_rate = -1.0;
  expectArgumentError([&] { QpController(c.model, c.plan, c.lqr, c.weights, bad); }, "option 'control_rate'");
  bad = {};
  bad.slack_weight = 0.0;
  expectArgumentError([&] { QpController(c.model, c.plan, c.lqr, c.weights, bad); }, "option 'slack_weight'");

  const std::vector<lqr::TvlqrSolution> none;
  expectArgumentError([&] { QpController(c.model, c.plan, none, c.weights); }, "argument 'lqr' has 0 TVLQR solutions");
  std::vector<lqr::TvlqrSolution> failed(1);
  failed[0].status = lqr::LqrStatus::kTooMuchWork;
  failed[0].message = "CVODE gave up at t = 0.5";
  expectArgumentError([&] { QpController(c.model, c.plan, failed, c.weights); }, "too much work");

  lqr::LqrWeights w = c.weights;
  w.r_diag(0) = 0.0;
  expectArgumentError([&] { QpController(c.model, c.plan, c.lqr, w); }, "r_diag");

  const multibody::Model other = robot("acrobot");
  expectArgumentError([&] { QpController(other, c.plan, c.lqr, lqr::LqrWeights::paperPlanar(2, 1)); }, "four_bar");
}

/// robots/pendulum with a contact point `top` on the arm 1 m above the pivot
/// (p = (−sin q, 0, cos q)), hanging at rest, and a plan that holds it still
/// with no contact in its mode.
struct TopPointPendulum {
  multibody::Model model;
  trajectory::Trajectory plan;
  lqr::LqrWeights weights = lqr::LqrWeights::paperPlanar(1, 1);
  std::vector<lqr::TvlqrSolution> lqr;

  static multibody::Model build() {
    std::ifstream f(std::string(DIRCON_ROBOTS_DIR) + "/pendulum/pendulum.urdf");
    std::stringstream urdf;
    urdf << f.rdbuf();
    multibody::ModelOptions o;
    o.planar = true;
    o.actuated = {"pivot"};
    o.torque_limits = {{"pivot", 20.0}};
    o.contacts = {{"top", "arm", Eigen::Vector3d(0, 0, 1)}};
    return multibody::buildModel(urdf.str(), o, "pendulum.urdf + a top contact");
  }
  static trajectory::Trajectory hanging(const multibody::Model& model) {
    const VectorXd t = VectorXd::LinSpaced(11, 0.0, 0.5);
    const MatrixXd X = MatrixXd::Zero(2, 11), U = MatrixXd::Zero(1, 11);
    trajectory::Mode mode{"hang", {}, trajectory::CubicHermiteSpline(t, X, X), trajectory::FirstOrderHold(t, U),
                          trajectory::FirstOrderHold(t, MatrixXd::Zero(0, 11)), t};
    return trajectory::Trajectory(model.name, 1, 1, {mode});
  }
  TopPointPendulum() : model(build()), plan(hanging(model)) {
    lqr::TvlqrOptions o;
    o.weights = weights;
    lqr.push_back(lqr::solveConstrainedTvlqr(model, plan, 0, o));
  }
};

TEST(QpController, InfeasibleQpIsAReportedStatusWithoutInput) {
  // Hanging (q = 0) and turning at ω = 3 rad/s with the top point on a
  // terrain at z = 1: the point touches (gap 0), moves along it (v_z = 0),
  // and its acceleration −ω² points into the terrain whatever the torque and
  // the contact force do (J_n = −sin q = 0): no QP point satisfies a_n ≥ 0.
  TopPointPendulum p;
  ASSERT_TRUE(p.lqr[0].ok()) << p.lqr[0].message;
  QpControllerOptions o;
  o.terrain = multibody::Terrain::flat(1.0);
  QpController ctl(p.model, p.plan, p.lqr, p.weights, o);
  const ControlStep s = ctl.step(0.1, (VectorXd(2) << 0.0, 3.0).finished());
  std::cout << s.message << "\n";
  EXPECT_EQ(s.status, ControlStatus::kQpInfeasible);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.u.size(), 0);  // never a torque
  ASSERT_EQ(s.contacts.size(), 1u);
  EXPECT_FALSE(s.planned[0]);
  EXPECT_NE(s.message.find("infeasible"), std::string::npos);
  EXPECT_NE(s.message.find("t = 0.1"), std::string::npos);

  // At rest the same point may stay (a_n = 0): feasible, with zero force needed.
  const ControlStep rest = ctl.step(0.1, VectorXd::Zero(2));
  ASSERT_TRUE(rest.ok()) << rest.message;
  EXPECT_NEAR(rest.u(0), 0.0, 1e-9);
  // Without the terrain there, no contact enters and the QP is the TVLQR's
  // (a slower turn, so that the torque limit of 20 N m is not active).
  QpController free(p.model, p.plan, p.lqr, p.weights);
  const ControlStep f = free.step(0.1, (VectorXd(2) << 0.0, 0.3).finished());
  ASSERT_TRUE(f.ok()) << f.message;
  EXPECT_TRUE(f.contacts.empty());
  EXPECT_LT(std::abs(f.u_lqr(0)), 20.0);
  EXPECT_NEAR(f.u(0), f.u_lqr(0), 1e-8 * (1 + std::abs(f.u_lqr(0))));
  // With a torque limit active the QP saturates where the TVLQR would not.
  const ControlStep sat = free.step(0.1, (VectorXd(2) << 0.0, 3.0).finished());
  ASSERT_TRUE(sat.ok()) << sat.message;
  EXPECT_LT(sat.u_lqr(0), -20.0);
  EXPECT_NEAR(sat.u(0), -20.0, 1e-9);
}

TEST(QpController, WarmStartReusesTheActiveSetOfTheSameContactSet) {
  const FourBarCase& c = fourBar();
  QpController ctl(c.model, c.plan, c.lqr, c.weights);
  const ControlStep a = ctl.step(0.2, c.plan.state(0.2));
  const ControlStep b = ctl.step(0.201, c.plan.state(0.201));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_FALSE(a.warm_started);
  EXPECT_TRUE(b.warm_started);
  ctl.reset();
  EXPECT_FALSE(ctl.step(0.202, c.plan.state(0.202)).warm_started);
}

/// max |J v̇ + J̇v − η| over the no-slip rows of eq. (24) (the equality rows
/// after the n dynamics and r_L loop rows) at the step's solution.
double noSlipResidual(const QpController& ctl, const ControlStep& s) {
  const qp::Problem& f = ctl.lastProblem();
  VectorXd z(f.numVariables());
  z << s.vdot, s.lambda_loop, s.u, s.beta, s.eta;
  const int first = static_cast<int>(s.vdot.size() + s.lambda_loop.size());
  const int rows = f.numEqualities() - first;
  if (rows == 0) return 0.0;
  return (f.A_eq.bottomRows(rows) * z - f.b_eq.tail(rows)).cwiseAbs().maxCoeff();
}

/// The same step in the reduced and the full (augmented) form.
void expectFormsAgree(const multibody::Model& model, const trajectory::Trajectory& plan,
                      const std::vector<lqr::TvlqrSolution>& lqr, const lqr::LqrWeights& weights,
                      QpControllerOptions o, double t, const VectorXd& x, const std::string& what,
                      double tol = 1e-7) {
  SCOPED_TRACE(what);
  o.eliminate_dynamics = true;
  QpController reduced(model, plan, lqr, weights, o);
  o.eliminate_dynamics = false;
  QpController full(model, plan, lqr, weights, o);
  const ControlStep a = reduced.step(t, x), b = full.step(t, x);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_EQ(a.contacts, b.contacts);
  // The reduced form drops (v̇, λ_L) and their n + r_L dynamics and loop rows.
  const int dropped = full.lastProblem().numEqualities() - reduced.lastSolverProblem().numEqualities();
  EXPECT_EQ(reduced.lastSolverProblem().numVariables(), reduced.lastProblem().numVariables() - dropped);
  EXPECT_EQ(full.lastProblem().numVariables(), full.lastSolverProblem().numVariables());
  const double scale_u = 1.0 + a.u.cwiseAbs().maxCoeff(), scale_a = 1.0 + a.vdot.cwiseAbs().maxCoeff();
  const double du = (a.u - b.u).cwiseAbs().maxCoeff() / scale_u;
  const double da = (a.vdot - b.vdot).cwiseAbs().maxCoeff() / scale_a;
  std::cout << what << ": " << reduced.lastSolverProblem().numVariables() << " vs "
            << full.lastSolverProblem().numVariables() << " QP variables, " << a.contacts.size()
            << " contacts; relative |du| " << du << ", |dvdot| " << da << "\n";
  EXPECT_LT(du, tol);
  EXPECT_LT(da, tol);
  if (a.contact_force.size() > 0) {
    // The split of the force among redundant contacts (toe and heel: J rank 6
    // of 8) is fixed only by ε_β‖β‖²; the augmented Hessian (condition ~1e12)
    // resolves it to ~3e-5 relative (measured), the reduced one's is diagonal.
    const double scale_f = 1.0 + a.contact_force.cwiseAbs().maxCoeff();
    EXPECT_LT((a.contact_force - b.contact_force).cwiseAbs().maxCoeff() / scale_f, 1e-4);
  }
  // The recovered (v̇, λ_L) satisfy the dynamics and loop rows of eq. (24),
  // and both forms the no-slip rows J v̇ + J̇v = η to round-off.
  const qp::Problem& f = reduced.lastProblem();
  VectorXd z(f.numVariables());
  z << a.vdot, a.lambda_loop, a.u, a.beta, a.eta;
  EXPECT_LT((f.A_eq * z - f.b_eq).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + f.b_eq.cwiseAbs().maxCoeff()));
  const double slip_a = noSlipResidual(reduced, a), slip_b = noSlipResidual(full, b);
  std::cout << "  no-slip rows: residual " << slip_a << " (reduced), " << slip_b << " (augmented); max |eta| "
            << (a.eta.size() ? a.eta.cwiseAbs().maxCoeff() : 0.0) << "\n";
  EXPECT_LE(slip_a, 1e-10);
  EXPECT_LE(slip_b, 1e-10);
}

/// planar_biped standing in its home pose on the `planned` sole points with
/// its TVLQR, every sole point kept in the QP, and a pushed state (base
/// moving forward at 0.05 m/s and pitching at −0.1 rad/s).
struct StandingBiped {
  multibody::Model model = robot("planar_biped");
  lqr::LqrWeights weights = lqr::LqrWeights::paperPlanar(model.nq(), model.nu());
  trajectory::Trajectory plan;
  std::vector<lqr::TvlqrSolution> lqr;
  VectorXd pushed;
  QpControllerOptions options;
  explicit StandingBiped(const std::vector<std::string>& planned)
      : plan(control_testing::standingPlan(model, planned, 0.2)) {
    const int n = model.nq();
    lqr::TvlqrOptions lo;
    lo.weights = weights;
    lqr.push_back(lqr::solveConstrainedTvlqr(model, plan, 0, lo));
    pushed = VectorXd::Zero(2 * n);
    pushed.head(n) = model.q_home;
    pushed(n + 0) = 0.05;
    pushed(n + 2) = -0.1;
    options.contact_gap_tolerance = 1e-2;
    options.separation_velocity = 1.0;  // keep every sole point in the QP
  }
};

TEST(QpController, ReducedAndFullFormsGiveTheSameStep) {
  {
    const FourBarCase& c = fourBar();
    const VectorXd x0 = c.plan.state(0.4);
    expectFormsAgree(c.model, c.plan, c.lqr, c.weights, {}, 0.4, c.el.map(x0(0) + 0.05, x0(3) - 0.2, x0.head(3)),
                     "four_bar (loops)");
  }
  // The planar biped standing on toes and heels, pushed: contacts, rank-deficient J.
  {
    const StandingBiped b(control_testing::allContacts(robot("planar_biped")));
    ASSERT_TRUE(b.lqr[0].ok()) << b.lqr[0].message;
    expectFormsAgree(b.model, b.plan, b.lqr, b.weights, b.options, 0.1, b.pushed, "planar_biped, 4 planned contacts");
  }
  {
    // Planned on the left foot only: the right toe and heel touch unplanned
    // (normal rows as inequalities).
    const StandingBiped b({"left_toe", "left_heel"});
    ASSERT_TRUE(b.lqr[0].ok()) << b.lqr[0].message;
    expectFormsAgree(b.model, b.plan, b.lqr, b.weights, b.options, 0.1, b.pushed,
                     "planar_biped, 2 planned + 2 unplanned contacts");
  }
}

TEST(QpController, SlackAndRegularisationWeightsOfAnyRatioGiveATorque) {
  // Issue 23: the reduced QP's Hessian is blkdiag(2R, 2ε_β I, 2w_η I); with
  // w_η ≥ 1e6 or ε_β ≤ 1e-10 (ratio ≥ 1e14) its Cholesky factor looked
  // singular, the solver fell back to its proximal iteration and the step
  // returned max_iterations without a torque. The controller now solves in
  // z̃ = D⁻¹z with D = diag(H)^(-1/2) on (u, β, η), where that block of the
  // Hessian is the identity whatever the weights.
  const StandingBiped b(control_testing::allContacts(robot("planar_biped")));
  ASSERT_TRUE(b.lqr[0].ok()) << b.lqr[0].message;
  const double weights[][2] = {{1e4, 1e-8}, {1e6, 1e-8}, {1e8, 1e-8}, {1e4, 1e-10}, {1e4, 1e-12}};
  for (const auto& w : weights) {
    QpControllerOptions o = b.options;
    o.slack_weight = w[0];
    o.force_regularization = w[1];
    std::ostringstream what;
    what << "slack_weight " << w[0] << ", force_regularization " << w[1];
    // The two forms agree to 1e-7 up to a ratio w_η/ε_β of 1e14, to 7e-6 at 1e16 (README).
    expectFormsAgree(b.model, b.plan, b.lqr, b.weights, o, 0.1, b.pushed, what.str(),
                     w[0] / w[1] > 1e15 ? 1e-5 : 1e-7);
  }
}

TEST(QpController, ForceRegularisationShiftsTheInputInProportionToIt) {
  // On the plan (x̃ = 0) the QP still trades ũᵀRũ against ε_β‖β‖²: u moves
  // off u₀ by an amount proportional to ε_β (src/control/README.md).
  const StandingBiped b(control_testing::allContacts(robot("planar_biped")));
  ASSERT_TRUE(b.lqr[0].ok()) << b.lqr[0].message;
  std::vector<double> shifts;
  for (double eps : {1e-8, 1e-9, 1e-10}) {
    QpControllerOptions o = b.options;
    o.force_regularization = eps;
    QpController ctl(b.model, b.plan, b.lqr, b.weights, o);
    const ControlStep s = ctl.step(0.1, b.plan.state(0.1));
    ASSERT_TRUE(s.ok()) << s.message;
    shifts.push_back((s.u - b.plan.input(0.1)).cwiseAbs().maxCoeff());
    std::cout << "force_regularization " << eps << ": |u - u0| = " << shifts.back() << " N m\n";
  }
  EXPECT_GT(shifts[0], 0.0);
  EXPECT_NEAR(shifts[1] / shifts[0], 0.1, 0.01);
  EXPECT_NEAR(shifts[2] / shifts[0], 0.01, 0.001);
}

TEST(QpController, EarlyImpactTakesTheNextModeLateImpactKeepsTheCurrentOne) {
  // planar_biped: mode 0 "left" on the left foot over [0, 0.1] s, mode 1
  // "double" on both feet over [0.1, 0.2] s (an impact of the right toe and
  // heel at t = 0.1 s), both standing still in the home pose.
  const multibody::Model biped = robot("planar_biped");
  const int n = biped.nq();
  const trajectory::Trajectory plan(
      biped.name, n, biped.nu(),
      {control_testing::standingMode(biped, {"left_toe", "left_heel"}, 0.0, 0.1, "left"),
       control_testing::standingMode(biped, control_testing::allContacts(biped), 0.1, 0.2, "double")});
  const lqr::LqrWeights w = lqr::LqrWeights::paperPlanar(n, biped.nu());
  lqr::TvlqrOptions lo;
  lo.weights = w;
  std::vector<lqr::TvlqrSolution> lqr;
  for (int j = 0; j < 2; ++j) {
    lqr.push_back(lqr::solveConstrainedTvlqr(biped, plan, j, lo));
    ASSERT_TRUE(lqr[j].ok()) << lqr[j].message;
  }
  QpControllerOptions o;  // 1 kHz, a window of 5 steps = 5 ms
  QpController ctl(biped, plan, lqr, w, o);
  VectorXd touching = VectorXd::Zero(2 * n), airborne = touching;
  touching.head(n) = biped.q_home;  // every sole point on the ground
  airborne.head(n) = biped.q_home;
  airborne(biped.jointIndex("base_z")) += 0.01;  // every point 1 cm up
  struct Case {
    double t;
    const VectorXd* x;
    int mode;
    double t_eval;
    ImpactTiming timing;
    size_t contacts;
  };
  const Case cases[] = {
      {0.097, &touching, 1, 0.1, ImpactTiming::kEarly, 4},   // the right foot landed 3 ms early
      {0.090, &touching, 0, 0.090, ImpactTiming::kOnTime, 4},  // 10 ms early: outside the window
      {0.097, &airborne, 0, 0.097, ImpactTiming::kOnTime, 0},
      {0.150, &airborne, 0, 0.1, ImpactTiming::kLate, 0},    // not landed yet: keep mode 0 at its end
      {0.150, &touching, 1, 0.150, ImpactTiming::kOnTime, 4},
      {0.300, &touching, 1, 0.2, ImpactTiming::kOnTime, 4},  // after the plan: its final point
  };
  for (const Case& c : cases) {
    const ControlStep s = ctl.step(c.t, *c.x);
    SCOPED_TRACE("t = " + std::to_string(c.t));
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_EQ(s.plan_mode, c.mode);
    EXPECT_DOUBLE_EQ(s.t_eval, c.t_eval);
    EXPECT_EQ(s.timing, c.timing) << toString(s.timing);
    EXPECT_EQ(s.contacts.size(), c.contacts);
    // The right foot is planned only in mode 1; the left in both.
    for (size_t k = 0; k < s.contacts.size(); ++k) {
      const bool right = biped.contacts[s.contacts[k]].name.rfind("right", 0) == 0;
      EXPECT_EQ(s.planned[k], !right || c.mode == 1) << biped.contacts[s.contacts[k]].name;
    }
  }
}

}  // namespace
}  // namespace dircon::control
