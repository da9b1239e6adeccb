// Known answers for the jump Riccati update of the hybrid TVLQR
// (lqr/jump_linearization.h, lqr/hybrid_tvlqr.h) on the box with a leg
// (tests/transcription/test_systems.h), with plans simulated here by fine RK4 of
// each mode's constrained dynamics:
//   (a) the saltation matrix Π̄ equals central differences of the nonlinear
//       hybrid flow map: a perturbed state at the switch time is carried to
//       its own (perturbed) switch time along the earlier mode, through the
//       nonlinear impact map (a KKT solve written here), and back to the
//       switch time along the later mode; Π_x equals differences of the
//       impact map alone;
//   (b) across every jump, x̃ᵀS⁻x̃ equals the later mode's cost-to-go of the
//       propagated perturbation to second order (the error shrinks as ε³);
//   (c) a release (no impulse) has Π_x = I, and Π̄ = I + a rank-one
//       time-sensitivity term that matches the nonlinear flow; Π̄ = I when
//       the release is time-triggered;
//   (d) the same on a DIRCON plan (transcription::planTrajectory of the box
//       dropping onto its foot, tests/transcription/hybrid_systems.h);
//   and bad input (another robot, no guard, another terrain, a jump that is
//   not the impact map, a grazing impact, NaN) is an error, a failed
//   integration a status.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <random>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "../transcription/test_systems.h"
#include "common/error.h"
#include "common/random.h"
#include "../transcription/hybrid_systems.h"
#include "transcription/manifold_check.h"
#include "transcription/plan_trajectory.h"
#include "lqr/hybrid_tvlqr.h"
#include "multibody/dynamics.h"

using namespace dircon;
using namespace dircon::lqr;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

using InputFn = std::function<VectorXd(double)>;

/// The box with a leg (x, z, pitch, hip) and its modes' dynamics.
struct BoxSystem {
  multibody::Model model = dircon::testing::boxWithLeg();
  mutable multibody::Data<double> data{model};
  int n = model.nq();

  multibody::ConstraintSet set(const std::vector<std::string>& contacts) const {
    return multibody::makeConstraintSet(model, contacts);
  }
  VectorXd rate(const multibody::ConstraintSet& s, const VectorXd& x, const VectorXd& u) const {
    const auto acc = multibody::constrainedForwardDynamics(model, data, s, x.head(n), x.tail(n), u);
    return (VectorXd(2 * n) << x.tail(n), acc.vdot).finished();
  }
  /// RK4 from (t0, x) to t1 (either direction) in `steps` steps.
  VectorXd flow(const multibody::ConstraintSet& s, const InputFn& u, VectorXd x, double t0, double t1,
                int steps) const {
    const double h = (t1 - t0) / steps;
    for (int k = 0; k < steps; ++k) {
      const double t = t0 + k * h;
      const VectorXd k1 = rate(s, x, u(t)), k2 = rate(s, x + 0.5 * h * k1, u(t + 0.5 * h)),
                     k3 = rate(s, x + 0.5 * h * k2, u(t + 0.5 * h)), k4 = rate(s, x + h * k3, u(t + h));
      x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return x;
  }
  /// Mean height of the listed contacts above z = 0.
  double meanGap(const std::vector<std::string>& contacts, const VectorXd& x) const {
    multibody::forwardKinematics(model, data, VectorXd(x.head(n)));
    double g = 0.0;
    for (const auto& c : contacts) g += multibody::pointPosition(data, model.contacts[model.contactIndex(c)])(2);
    return g / contacts.size();
  }
  /// Mean normal (z) force of the listed contacts of set `s` at (x, u).
  double meanNormalForce(const std::vector<std::string>& all, const std::vector<std::string>& released,
                         const VectorXd& x, const VectorXd& u) const {
    const auto s = set(all);
    const auto acc = multibody::constrainedForwardDynamics(model, data, s, x.head(n), x.tail(n), u);
    double f = 0.0;
    for (const auto& c : released) {
      const int k = static_cast<int>(std::find(all.begin(), all.end(), c) - all.begin());
      f += acc.lambda(multibody::contactRowOffset(model, s, k) + 1);  // planar rows (x, z)
    }
    return f / released.size();
  }
  /// The inelastic impact by the full KKT system [H Jᵀ; J 0](v⁺, −Λ) = (H v⁻, 0),
  /// complete orthogonal decomposition (J may be rank-deficient).
  VectorXd impact(const multibody::ConstraintSet& s, const VectorXd& x) const {
    multibody::forwardKinematics(model, data, VectorXd(x.head(n)));
    const MatrixXd H = multibody::massMatrix(model, data);
    MatrixXd J;
    multibody::constraintKinematics<double>(model, data, s, nullptr, &J, nullptr);
    const Eigen::Index d = J.rows();
    MatrixXd K = MatrixXd::Zero(n + d, n + d);
    K << H, J.transpose(), J, MatrixXd::Zero(d, d);
    VectorXd rhs = VectorXd::Zero(n + d);
    rhs.head(n) = H * x.tail(n);
    const VectorXd sol = K.completeOrthogonalDecomposition().solve(rhs);
    return (VectorXd(2 * n) << x.head(n), sol.head(n)).finished();
  }

  /// One mode simulated from x0 on [t0, t1]: N intervals of 20 RK4 steps.
  trajectory::Mode mode(const std::string& name, const std::vector<std::string>& contacts, const VectorXd& x0,
                        double t0, double t1, int N, const InputFn& u) const {
    const auto s = set(contacts);
    const VectorXd t = VectorXd::LinSpaced(N + 1, t0, t1);
    const int d = multibody::constraintRows(model, s);
    MatrixXd X(2 * n, N + 1), Xd(2 * n, N + 1), U(model.nu(), N + 1), L(d, N + 1);
    VectorXd x = x0;
    for (int i = 0; i <= N; ++i) {
      if (i > 0) x = flow(s, u, x, t(i - 1), t(i), 20);
      X.col(i) = x;
      U.col(i) = u(t(i));
      Xd.col(i) = rate(s, x, U.col(i));
      L.col(i) = multibody::constrainedForwardDynamics(model, data, s, x.head(n), x.tail(n), U.col(i)).lambda;
    }
    return trajectory::Mode{name, contacts, trajectory::CubicHermiteSpline(t, X, Xd), trajectory::FirstOrderHold(t, U),
                            trajectory::FirstOrderHold(t, L), t};
  }
  /// The time the flight from (t0, x0) brings the contacts' mean gap to 0.
  double touchdown(const std::vector<std::string>& contacts, const VectorXd& x0, double t0, const InputFn& u) const {
    const auto free = set({});
    const double h = 1e-3;
    VectorXd x = x0;
    double t = t0;
    for (int k = 0; k < 5000; ++k, t += h) {
      const VectorXd xn = flow(free, u, x, t, t + h, 1);
      if (meanGap(contacts, xn) < 0.0) {
        double lo = 0.0, hi = h;  // bisection on the step length
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          (meanGap(contacts, flow(free, u, x, t, t + mid, 4)) > 0.0 ? lo : hi) = mid;
        }
        return t + 0.5 * (lo + hi);
      }
      x = xn;
    }
    ADD_FAILURE() << "no touchdown";
    return t;
  }
};

InputFn linearInput(double a, double b, double t0) {
  return [=](double t) { return VectorXd::Constant(1, a + b * (t - t0)); };
}

/// Flight from a tilted, spinning pose onto the foot, then standing on it:
/// the impact of a full-rank set (2 rows). With `release`, a third mode
/// (flight again) after a release at t_s + 0.15 s.
struct FootPlan {
  double t_impact = 0.0, t_release = 0.0;
  InputFn u_flight = linearInput(0.3, 1.0, 0.0), u_stand, u_flight2;
  std::vector<trajectory::Mode> modes;
  FootPlan(const BoxSystem& sys, bool release) {
    VectorXd x0(8);
    x0 << 0.0, 0.62, 0.1, 0.2, 0.3, -0.4, 0.5, -0.7;
    t_impact = sys.touchdown({"foot"}, x0, 0.0, u_flight);
    modes.push_back(sys.mode("flight", {}, x0, 0.0, t_impact, 20, u_flight));
    const VectorXd xm = modes.back().state.value(t_impact);
    u_stand = linearInput(-0.2, 0.5, t_impact);
    const double t_end = t_impact + (release ? 0.15 : 0.25);
    modes.push_back(sys.mode("stand", {"foot"}, sys.impact(sys.set({"foot"}), xm), t_impact, t_end, 20, u_stand));
    if (!release) return;
    t_release = t_end;
    u_flight2 = linearInput(0.4, -1.0, t_release);
    modes.push_back(sys.mode("flight_again", {}, modes.back().state.value(t_release), t_release, t_release + 0.1, 10,
                             u_flight2));
  }
  trajectory::Trajectory plan(const BoxSystem& sys) const {
    return trajectory::Trajectory(sys.model.name, sys.n, sys.model.nu(), modes);
  }
};

/// The nonlinear hybrid flow map of a transition at t_s: x⁻ + δ at t_s, to
/// the guard along the earlier mode, the reset there, back to t_s along the
/// later mode (the file comment's (a)).
struct HybridFlow {
  const BoxSystem& sys;
  multibody::ConstraintSet pre, post;
  InputFn u_pre, u_post;
  std::function<double(const VectorXd&, double)> guard;  ///< g(x, t) − g_s
  bool impact = true;
  double t_s = 0.0;

  VectorXd operator()(const VectorXd& x) const {
    auto along = [&](double tau) { return sys.flow(pre, u_pre, x, t_s, tau, 4); };
    double t_a = t_s, t_b = t_s + 1e-4;  // secant on τ
    double g_a = guard(along(t_a), t_a), g_b = guard(along(t_b), t_b);
    for (int it = 0; it < 50 && g_b != 0.0 && g_b != g_a; ++it) {
      const double t_c = t_b - g_b * (t_b - t_a) / (g_b - g_a);
      t_a = t_b;
      g_a = g_b;
      t_b = t_c;
      g_b = guard(along(t_b), t_b);
    }
    const VectorXd x_switch = along(t_b);
    const VectorXd x_reset = impact ? sys.impact(post, x_switch) : x_switch;
    return sys.flow(post, u_post, x_reset, t_b, t_s, 4);
  }
};

/// Central differences of f at x (columns of the identity, step e).
MatrixXd centralDifferences(const std::function<VectorXd(const VectorXd&)>& f, const VectorXd& x, double e) {
  MatrixXd D(x.size(), x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    VectorXd xp = x, xm = x;
    xp(j) += e;
    xm(j) -= e;
    D.col(j) = (f(xp) - f(xm)) / (2 * e);
  }
  return D;
}

double relativeGap(const MatrixXd& a, const MatrixXd& b) { return (a - b).norm() / b.norm(); }

HybridFlow footImpactFlow(const BoxSystem& sys, const FootPlan& fp) {
  return HybridFlow{sys,
                    sys.set({}),
                    sys.set({"foot"}),
                    fp.u_flight,
                    fp.u_stand,
                    [&sys](const VectorXd& x, double) { return sys.meanGap({"foot"}, x); },
                    true,
                    fp.t_impact};
}

HybridFlow footReleaseFlow(const BoxSystem& sys, const FootPlan& fp, double g_s) {
  return HybridFlow{sys,
                    sys.set({"foot"}),
                    sys.set({}),
                    fp.u_stand,
                    fp.u_flight2,
                    [&sys, &fp, g_s](const VectorXd& x, double t) {
                      return sys.meanNormalForce({"foot"}, {"foot"}, x, fp.u_stand(t)) - g_s;
                    },
                    false,
                    fp.t_release};
}

/// Π_x against differences of the impact map, Π̄ against differences of the
/// hybrid flow, and the time sensitivity large enough to matter.
void expectImpactMatchesFlow(const BoxSystem& sys, const JumpLinearization& J, const HybridFlow& flow,
                             const std::string& label) {
  const MatrixXd Pi_x_fd =
      centralDifferences([&](const VectorXd& x) { return sys.impact(flow.post, x); }, J.x_minus, 1e-6);
  const MatrixXd Pi_bar_fd = centralDifferences(flow, J.x_minus, 1e-6);
  const double gap_x = relativeGap(J.Pi_x, Pi_x_fd), gap_bar = relativeGap(J.Pi_bar, Pi_bar_fd);
  const double salt = relativeGap(J.Pi_bar, J.Pi_x);
  std::cout << label << " at t = " << J.t << ": Π_x vs differences " << gap_x << ", Π̄ vs the hybrid flow " << gap_bar
            << ", |Π̄ − Π_x|/|Π_x| = " << salt << "\n";
  EXPECT_LT(gap_x, 1e-8) << label;
  EXPECT_LT(gap_bar, 1e-7) << label;
  EXPECT_GT(salt, 0.05) << label;  // the time sensitivity matters, so the test discriminates
}

}  // namespace

TEST(JumpLinearization, ImpactMatchesTheNonlinearHybridFlow) {
  const BoxSystem sys;
  // Onto the foot (2 rows, full rank).
  {
    const FootPlan fp(sys, false);
    const trajectory::Trajectory plan = fp.plan(sys);
    const JumpLinearization J = linearizeJump(sys.model, plan, 1);
    EXPECT_EQ(J.kind, TransitionKind::kImpact);
    EXPECT_LT(J.jump_residual, 1e-12);
    EXPECT_LT(std::abs(J.guard_value), 1e-12);
    EXPECT_LT(J.guard_rate, -0.1);  // the foot approaches
    expectImpactMatchesFlow(sys, J, footImpactFlow(sys, fp), "foot impact");
    const auto post = sys.set({"foot"});
    // The post-impact velocity holds the contact: J⁺ Π = 0.
    multibody::forwardKinematics(sys.model, sys.data, VectorXd(J.x_minus.head(4)));
    MatrixXd Jc;
    multibody::constraintKinematics<double>(sys.model, sys.data, post, nullptr, &Jc, nullptr);
    EXPECT_LT((Jc * J.Pi_x.bottomRightCorner(4, 4)).norm(), 1e-12);
  }
  // Onto both box corners at once (4 rows, rank 3), translating with no
  // spin: one impact time for the mean gap of the two corners.
  {
    VectorXd x0(8);
    x0 << 0.0, 0.35, 0.0, 1.5, 0.2, -0.5, 0.0, 0.0;
    const InputFn u0 = linearInput(0.0, 0.0, 0.0), u1 = linearInput(0.1, 0.0, 0.0);
    const std::vector<std::string> corners{"corner_front", "corner_back"};
    const double ti = sys.touchdown(corners, x0, 0.0, u0);
    std::vector<trajectory::Mode> modes{sys.mode("flight", {}, x0, 0.0, ti, 10, u0)};
    const VectorXd xm = modes[0].state.value(ti);
    modes.push_back(sys.mode("landed", corners, sys.impact(sys.set(corners), xm), ti, ti + 0.2, 10, u1));
    const trajectory::Trajectory plan(sys.model.name, 4, 1, modes);
    const JumpLinearization J = linearizeJump(sys.model, plan, 1);
    EXPECT_EQ(J.guard_contacts, corners);
    const HybridFlow flow{sys, sys.set({}), sys.set(corners), u0, u1,
                          [&](const VectorXd& x, double) { return sys.meanGap(corners, x); }, true, ti};
    expectImpactMatchesFlow(sys, J, flow, "two-corner impact (rank 3 of 4)");
  }
}

TEST(JumpLinearization, ReleaseIsIdentityUpToTheTimeSensitivity) {
  const BoxSystem sys;
  const FootPlan fp(sys, true);
  const trajectory::Trajectory plan = fp.plan(sys);
  const JumpLinearization J = linearizeJump(sys.model, plan, 2);
  EXPECT_EQ(J.kind, TransitionKind::kRelease);
  EXPECT_EQ(J.jump_residual, 0.0);
  EXPECT_EQ((J.Pi_x - MatrixXd::Identity(8, 8)).norm(), 0.0);
  // Π̄ − I = (f⁺ − f⁻)∇g/(dg/dt): rank one, nonzero (λ_n > 0 at the switch).
  const Eigen::JacobiSVD<MatrixXd> svd(J.Pi_bar - MatrixXd::Identity(8, 8));
  const VectorXd sv = svd.singularValues();
  std::cout << "release: λ_n = " << J.guard_value << " N, dλ_n/dt = " << J.guard_rate << " N/s, singular values of Π̄ − I: "
            << sv(0) << ", " << sv(1) << "\n";
  EXPECT_GT(J.guard_value, 1.0);
  EXPECT_GT(sv(0), 1e-3);
  EXPECT_LT(sv(1), 1e-12 * sv(0));
  // And it is the derivative of the nonlinear flow with the force guard.
  const HybridFlow flow = footReleaseFlow(sys, fp, J.guard_value);
  const MatrixXd Pi_bar_fd = centralDifferences(flow, J.x_minus, 1e-6);
  const double gap = relativeGap(J.Pi_bar, Pi_bar_fd);
  std::cout << "release: Π̄ vs the hybrid flow " << gap << "\n";
  EXPECT_LT(gap, 1e-6);
  // Time-triggered: the identity.
  JumpOptions timed;
  timed.release_guard = ReleaseGuard::kTime;
  const JumpLinearization Jt = linearizeJump(sys.model, plan, 2, timed);
  EXPECT_FALSE(Jt.time_sensitivity);
  EXPECT_EQ((Jt.Pi_bar - MatrixXd::Identity(8, 8)).norm(), 0.0);
}

TEST(HybridTvlqr, CostToGoAcrossEveryJumpToSecondOrder) {
  const BoxSystem sys;
  const FootPlan fp(sys, true);
  const trajectory::Trajectory plan = fp.plan(sys);
  HybridTvlqrOptions opt;
  opt.tvlqr.weights = LqrWeights::paperPlanar(4, 1);
  const HybridTvlqrSolution sol = solveHybridConstrainedTvlqr(sys.model, plan, opt);
  ASSERT_TRUE(sol.ok()) << sol.message;
  ASSERT_EQ(sol.numModes(), 3);
  ASSERT_EQ(sol.jumps.size(), 2u);
  const std::uint64_t seed = 20261215;
  std::cout << "seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  const std::vector<HybridFlow> flows{footImpactFlow(sys, fp), footReleaseFlow(sys, fp, sol.jumps[1].guard_value)};
  for (int j = 1; j <= 2; ++j) {
    const JumpLinearization& J = sol.jumps[j - 1];
    const TvlqrSolution &before = sol.mode(j - 1), &after = sol.mode(j);
    const double ts = J.t;
    // S⁻ at the end of mode j − 1 is Π̄ᵀS⁺Π̄ projected onto its tangent plane.
    const MatrixXd& P = before.P.back();
    const MatrixXd S_proj = P.transpose() * P * sol.S_minus[j - 1] * P.transpose() * P;
    EXPECT_LT(relativeGap(before.S.back(), S_proj), 1e-9);
    EXPECT_LT(relativeGap(sol.S_minus[j - 1], J.Pi_bar.transpose() * after.S.front() * J.Pi_bar), 1e-12);
    // A random direction in mode j − 1's tangent plane.
    VectorXd r(8);
    for (int i = 0; i < 8; ++i) r(i) = standardNormal(rng);
    VectorXd dir = P.transpose() * (P * r);
    dir.normalize();
    double err_prev = 0.0;
    for (double eps : {2e-3, 1e-3, 5e-4}) {
      const VectorXd xt = eps * dir;
      const double V_minus = before.costToGo(ts, xt);
      const VectorXd xt_plus = flows[j - 1](J.x_minus + xt) - J.x_plus;
      const double V_plus = after.costToGo(ts, xt_plus);
      const double err = std::abs(V_minus - V_plus);
      std::cout << "jump " << j << " (" << (j == 1 ? "impact" : "release") << "), ε = " << eps << ": V⁻ = " << V_minus
                << ", V⁺ = " << V_plus << ", |V⁻ − V⁺|/V⁻ = " << err / V_minus
                << (err_prev > 0 ? ", error ratio " + std::to_string(err / err_prev) : "") << "\n";
      EXPECT_GT(V_minus, 0.0);
      EXPECT_LT(err / V_minus, 50 * eps);
      // Without the time sensitivity (Π_x in place of Π̄) the match fails.
      const VectorXd xt_no_salt = J.Pi_x * xt;
      EXPECT_GT(std::abs(xt_no_salt.dot(after.S.front() * xt_no_salt) - V_plus) / V_minus, 0.01);
      if (err_prev > 0) {
        EXPECT_GT(err / err_prev, 1.0 / 16);  // cubic: 1/8 per halving
        EXPECT_LT(err / err_prev, 1.0 / 5);
      }
      err_prev = err;
    }
    // The time lookup takes the later mode at the switch.
    EXPECT_EQ(sol.modeAt(ts), j);
    EXPECT_LT(relativeGap(sol.costToGoMatrix(ts), after.S.front()), 1e-12);
    EXPECT_EQ(sol.modeAt(ts - 1e-9), j - 1);
    // Per-mode lookups clamp to the mode: an early impact reads S⁺, K⁺.
    EXPECT_EQ((sol.costToGoMatrix(j, ts - 0.01) - after.S.front()).norm(), 0.0);
    EXPECT_EQ((sol.gain(j, ts - 0.01) - after.K.front()).norm(), 0.0);
    EXPECT_EQ((sol.costToGoMatrix(j - 1, ts + 0.01) - before.costToGoMatrix(ts)).norm(), 0.0);
  }
  // A one-mode plan: the single-mode solver.
  const trajectory::Trajectory one(sys.model.name, 4, 1, {plan.mode(1)});
  const HybridTvlqrSolution s1 = solveHybridConstrainedTvlqr(sys.model, one, opt);
  const TvlqrSolution s0 = solveConstrainedTvlqr(sys.model, one, 0, opt.tvlqr);
  ASSERT_TRUE(s1.ok() && s0.ok());
  EXPECT_EQ((s1.costToGoMatrix(fp.t_impact) - s0.costToGoMatrix(fp.t_impact)).norm(), 0.0);
  EXPECT_EQ((s1.gain(fp.t_impact + 0.1) - s0.gain(fp.t_impact + 0.1)).norm(), 0.0);
}

TEST(HybridTvlqr, BadInputIsAnErrorAndAFailedIntegrationAStatus) {
  const BoxSystem sys;
  const FootPlan fp(sys, false);
  const trajectory::Trajectory plan = fp.plan(sys);
  auto expectError = [&](const std::function<void()>& call, const std::string& text) {
    try {
      call();
      ADD_FAILURE() << "no ArgumentError (expected '" << text << "')";
    } catch (const ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  // Another robot's plan.
  const multibody::Model other = dircon::testing::pendulumMinimal();
  expectError([&] { solveHybridConstrainedTvlqr(other, plan); }, "does not belong");
  // Two modes with the same contacts: no guard.
  {
    const trajectory::Mode& f = plan.mode(0);
    const double tm = 0.5 * (f.startTime() + f.endTime());
    const trajectory::Mode a = sys.mode("flight_a", {}, f.state.value(0.0), 0.0, tm, 5, fp.u_flight);
    const trajectory::Mode b = sys.mode("flight_b", {}, a.state.value(tm), tm, f.endTime(), 5, fp.u_flight);
    const trajectory::Trajectory same(sys.model.name, 4, 1, {a, b});
    expectError([&] { solveHybridConstrainedTvlqr(sys.model, same); }, "no guard");
  }
  // Another terrain.
  HybridTvlqrOptions raised;
  raised.jump.terrain = multibody::Terrain::flat(0.05);
  expectError([&] { solveHybridConstrainedTvlqr(sys.model, plan, raised); }, "from the terrain");
  // A post-impact state that is not the impact map (v⁺ = v⁻).
  {
    const VectorXd xm = plan.mode(0).state.value(fp.t_impact);
    const trajectory::Mode bad = sys.mode("stand", {"foot"}, xm, fp.t_impact, fp.t_impact + 0.1, 5, fp.u_stand);
    const trajectory::Trajectory wrong(sys.model.name, 4, 1, {plan.mode(0), bad});
    expectError([&] { linearizeJump(sys.model, wrong, 1); }, "impact map");
  }
  // A grazing impact (here: a tolerance above the approach speed).
  JumpOptions graze;
  graze.grazing_tolerance = 100.0;
  expectError([&] { linearizeJump(sys.model, plan, 1, graze); }, "grazing");
  // Transition index, NaN options and terminal cost, q_nominal lists.
  expectError([&] { linearizeJump(sys.model, plan, 0); }, "argument 'to'");
  JumpOptions nan_tol;
  nan_tol.guard_tolerance = std::nan("");
  expectError([&] { linearizeJump(sys.model, plan, 1, nan_tol); }, "guard_tolerance");
  MatrixXd S_nan = MatrixXd::Identity(8, 8);
  S_nan(3, 3) = std::nan("");
  expectError([&] { solveConstrainedTvlqr(sys.model, plan, 1, TvlqrOptions(), S_nan); }, "S_end");
  expectError([&] { solveConstrainedTvlqr(sys.model, plan, 1, TvlqrOptions(), MatrixXd::Identity(6, 6)); }, "S_end");
  HybridTvlqrOptions qn;
  qn.q_nominal = {VectorXd()};
  expectError([&] { solveHybridConstrainedTvlqr(sys.model, plan, qn); }, "q_nominal");
  HybridTvlqrOptions qn_single;
  qn_single.tvlqr.q_nominal = VectorXd::Zero(4);
  expectError([&] { solveHybridConstrainedTvlqr(sys.model, plan, qn_single); }, "q_nominal");
  // A failed integration: the mode's status, no gain.
  HybridTvlqrOptions tight;
  tight.tvlqr.max_steps = 1;
  tight.tvlqr.rtol = tight.tvlqr.atol = 1e-14;
  const HybridTvlqrSolution failed = solveHybridConstrainedTvlqr(sys.model, plan, tight);
  EXPECT_FALSE(failed.ok());
  EXPECT_EQ(failed.status, LqrStatus::kTooMuchWork) << toString(failed.status) << ": " << failed.message;
  EXPECT_NE(failed.message.find("mode 1 'stand'"), std::string::npos) << failed.message;
  EXPECT_TRUE(failed.modes.empty());
  EXPECT_THROW(failed.gain(0.1), LqrFailure);
  EXPECT_THROW(failed.mode(0), LqrFailure);
  // A good solution refuses a NaN state error and times outside the plan.
  const HybridTvlqrSolution good = solveHybridConstrainedTvlqr(sys.model, plan);
  ASSERT_TRUE(good.ok()) << good.message;
  VectorXd bad = VectorXd::Zero(8);
  bad(5) = std::nan("");
  EXPECT_THROW(good.costToGo(0.05, bad), ArgumentError);
  EXPECT_THROW(good.gain(plan.endTime() + 1.0), ArgumentError);
  EXPECT_THROW(good.mode(2), ArgumentError);
  EXPECT_THROW(good.costToGoMatrix(2, 0.1), ArgumentError);
  EXPECT_THROW(good.gain(0, std::nan("")), ArgumentError);
}

TEST(HybridTvlqr, RunsOnADirconLandingPlan) {
  // The box drops 0.3 m onto its foot (tests/transcription/test_hybrid.cpp): DIRCON,
  // then the plan of the solution, then the hybrid TVLQR through its impact.
  const BoxSystem sys;
  transcription::Transcription tr(sys.model, dircon::testing::footDropModes(6), {});
  VectorXd x0 = VectorXd::Zero(8);
  x0.head(4) << 0.0, 0.8, 0.0, 0.0;
  tr.fixState(0, 0, x0);
  tr.addEffortCost(VectorXd::Ones(1));
  tr.addForceRegularization(1e-6);
  const nlp::SolveResult r = transcription::solveAndCheck(tr, nlp::IpoptOptions{});
  ASSERT_TRUE(nlp::isSuccess(r.status)) << r.message;
  const trajectory::Trajectory plan = transcription::planTrajectory(tr, r.z);
  const HybridTvlqrSolution sol = solveHybridConstrainedTvlqr(sys.model, plan);
  ASSERT_TRUE(sol.ok()) << sol.message;
  const JumpLinearization& J = sol.jumps.at(0);
  std::cout << "DIRCON landing: impact at t = " << J.t << ", jump residual " << J.jump_residual
            << ", foot speed " << J.guard_rate << " m/s\n";
  EXPECT_NEAR(J.t, std::sqrt(2.0 * 0.3 / 9.81), 1e-6);
  EXPECT_NEAR(J.guard_rate, -std::sqrt(2.0 * 9.81 * 0.3), 1e-4);
  // Across the jump, to second order, against the nonlinear hybrid flow
  // (inputs held at their switch values: a second-order change).
  const trajectory::Mode &flight = plan.mode(0), &stand = plan.mode(1);
  const InputFn u_pre = [&](double) { return flight.input.value(J.t); };
  const InputFn u_post = [&](double) { return stand.input.value(J.t); };
  const HybridFlow flow{sys, sys.set({}), sys.set({"foot"}), u_pre, u_post,
                        [&](const VectorXd& x, double) { return sys.meanGap({"foot"}, x); }, true, J.t};
  const VectorXd x_nominal = flow(J.x_minus);
  // At this exactly vertical pose J_r v⁻ has an entry that is exactly 0 with
  // a nonzero q-derivative (the case Eigen's vector triangular solve gets
  // wrong under autodiff: jump_linearization.h).
  expectImpactMatchesFlow(sys, J, flow, "DIRCON landing");
  VectorXd dir(8);
  dir << 0.3, -0.5, 0.8, 0.2, 0.6, 0.4, -0.7, 1.0;
  dir.normalize();
  double err_prev = 0.0;
  for (double eps : {1e-3, 5e-4}) {
    const VectorXd xt = eps * dir;
    const double V_minus = sol.mode(0).costToGo(J.t, xt);
    const double V_plus = sol.mode(1).costToGo(J.t, flow(J.x_minus + xt) - x_nominal);
    const double err = std::abs(V_minus - V_plus);
    std::cout << "ε = " << eps << ": |V⁻ − V⁺|/V⁻ = " << err / V_minus << "\n";
    EXPECT_LT(err / V_minus, 50 * eps);
    if (err_prev > 0) {
      EXPECT_LT(err / err_prev, 1.0 / 5);
    }
    err_prev = err;
  }
  EXPECT_TRUE(sol.gain(0.0).allFinite());
}
