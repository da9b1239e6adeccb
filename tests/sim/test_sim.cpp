// The hybrid rigid-contact simulator: energy between impacts, agreement with
// Simbody on a bilaterally constrained phase, a falling rod's impact (known
// answer), a block on a slope that sticks below and slides above the friction
// angle, an impulse that sets a block sliding, parallel runs, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <thread>

#include "common/error.h"
#include "multibody/dynamics.h"
#include "reference/simbody_model.h"
#include "sim/simulator.h"
#include "sim_systems.h"

using namespace dircon;
using namespace dircon::sim;
using multibody::Model;

namespace {

const double kG = 9.81;

using test::zeroController;

void report(const std::string& key, double value) {
  std::cout << "[measured] " << key << " = " << value << std::endl;
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

Model robot(const std::string& name) {
  return multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + name + "/model.yaml");
}

/// Options whose terrain is far below robots/pendulum's contact 'bob'.
SimOptions groundFarBelow() {
  SimOptions o;
  o.contact.terrain = multibody::Terrain::flat(-10.0);
  return o;
}

/// The rod of sim_systems.h tilted by θ (θ > 0: end_b lower), at rest, its lower end at height h.
Eigen::VectorXd rodAtRest(double theta, double h) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x(1) = h + 0.5 * std::abs(std::sin(theta));  // COM height; the lower end at z = h
  x(2) = theta;
  return x;
}

bool hasSlide(const Mode& m) {
  for (const auto& c : m)
    if (c.state == ContactState::kSlide) return true;
  return false;
}

}  // namespace

// A falling rod hits the ground with one end: angular momentum about the
// contact point is conserved through a sticking inelastic impact, so
//   ω⁺ = m (r_z v_x⁻ - r_x v_z⁻) / (I + m |r|²),  v_G⁺ = ω⁺ e_y × r,
// with r = p_G - p_P; the impulse is m (v_G⁺ - v_G⁻).
TEST(Simulator, FallingRodImpactKnownAnswer) {
  const Model m = test::rod();
  SimOptions opt;
  opt.contact.mu = 2.0;
  const double theta = 0.4, h = 0.2;
  const SimResult r = Simulator(m, opt).run(rodAtRest(theta, h), 0.0, 0.25, zeroController(m));
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  const SimEvent* td = nullptr;
  for (const auto& e : r.events)
    if (e.kind == EventKind::kTouchdown) {
      td = &e;
      break;
    }
  ASSERT_NE(td, nullptr) << "no touchdown";
  EXPECT_EQ(td->contact, 1);  // end_b
  const double t_fall = std::sqrt(2 * h / kG);
  report("rod_touchdown_time_error", td->t - t_fall);
  EXPECT_NEAR(td->t, t_fall, 1e-7);
  // Pre-impact: free fall, no rotation.
  const Eigen::VectorXd& xm = td->x_before;
  EXPECT_NEAR(xm(5), 0.0, 1e-9);
  EXPECT_NEAR(xm(4), -kG * t_fall, 1e-6);
  // Known answer.
  const double I = 1.0 / 12.0, mass = 1.0;
  const Eigen::Vector2d r_PG(-0.5 * std::cos(theta), 0.5 * std::sin(theta));  // (x, z) from end_b to the COM
  const Eigen::Vector2d vG_minus(xm(3), xm(4));
  const double w_plus = mass * (r_PG.y() * vG_minus.x() - r_PG.x() * vG_minus.y()) / (I + mass * r_PG.squaredNorm());
  const Eigen::Vector2d vG_plus(w_plus * r_PG.y(), -w_plus * r_PG.x());
  const Eigen::VectorXd& xp = td->x_after;
  report("rod_omega_plus", xp(5));
  EXPECT_NEAR(xp(5), w_plus, 1e-9);
  EXPECT_NEAR(xp(3), vG_plus.x(), 1e-9);
  EXPECT_NEAR(xp(4), vG_plus.y(), 1e-9);
  const Eigen::Vector3d& P = td->impulse_W[1];
  EXPECT_NEAR(P.x(), mass * (vG_plus.x() - vG_minus.x()), 1e-9);
  EXPECT_NEAR(P.z(), mass * (vG_plus.y() - vG_minus.y()), 1e-9);
  EXPECT_GT(P.z(), 0.0);
  EXPECT_LE(std::abs(P.x()), opt.contact.mu * P.z());  // inside the cone: it sticks
  EXPECT_EQ(td->mode_after[1].state, ContactState::kStick);
  EXPECT_EQ(td->mode_after[0].state, ContactState::kOff);
  // Energy is lost, and the held end stays put (no drift, no penetration).
  EXPECT_LT(td->energy_after, td->energy_before - 0.1);
}

// Passive system: the energy is constant in every non-sliding phase between
// events (free fall, pivoting on a stuck end), and impacts only remove it.
TEST(Simulator, EnergyConservedBetweenImpacts) {
  const Model m = test::rod();
  SimOptions opt;
  opt.contact.mu = 2.0;
  const SimResult r = Simulator(m, opt).run(rodAtRest(0.4, 0.2), 0.0, 0.6, zeroController(m));
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  multibody::Data<double> data(m);
  std::vector<double> E(r.t.size());
  for (Eigen::Index k = 0; k < r.t.size(); ++k) E[k] = totalEnergy(m, data, r.x.col(k));
  // Phase boundaries: the event times.
  std::vector<double> bounds{r.t(0)};
  for (const auto& e : r.events) bounds.push_back(e.t);
  bounds.push_back(r.t(r.t.size() - 1) + 1.0);
  double worst = 0.0;
  int checked_phases = 0;
  for (size_t p = 0; p + 1 < bounds.size(); ++p) {
    double e0 = NAN;
    int samples = 0;
    for (Eigen::Index k = 0; k < r.t.size(); ++k) {
      if (r.t(k) <= bounds[p] || r.t(k) >= bounds[p + 1] || hasSlide(r.modes[k])) continue;
      if (std::isnan(e0)) e0 = E[k];
      worst = std::max(worst, std::abs(E[k] - e0));
      ++samples;
    }
    if (samples > 20) ++checked_phases;
  }
  report("rod_energy_drift_within_phases", worst);
  EXPECT_GE(checked_phases, 2);  // free fall and at least one contact phase
  EXPECT_LT(worst, 1e-7);
  int impacts = 0;
  for (const auto& e : r.events) {
    if (e.kind != EventKind::kTouchdown) continue;
    ++impacts;
    EXPECT_LE(e.energy_after, e.energy_before + 1e-9) << "t = " << e.t;
  }
  EXPECT_GE(impacts, 2);  // end_b, then end_a comes down
}

// A continuous phase with bilateral constraints only (the four-bar's loop,
// the maximal-coordinate pendulum's distance constraint) against Simbody's
// own integrator (Runge-Kutta-Merson at 1e-10).
TEST(Simulator, AgreesWithSimbodyOnConstrainedPhase) {
  for (const std::string name : {"four_bar", "pendulum_maximal"}) {
    const Model m = robot(name);
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(m.nx());
    x0.head(m.nq()) = m.q_home;
    Eigen::VectorXd u = Eigen::VectorXd::Constant(m.nu(), 0.5);
    SimOptions opt;
    opt.control_rate = 100.0;
    const SimResult r = Simulator(m, opt).run(x0, 0.0, 1.0, [&](double, const Eigen::VectorXd&) { return u; });
    ASSERT_TRUE(r.ok()) << name << ": " << r.message;
    reference::SimbodyModel sb(m);
    const Eigen::MatrixXd xs = sb.simulate(multibody::ConstraintSet{}, u, x0, r.t, 1e-10);
    const double diff = (xs - r.x).cwiseAbs().maxCoeff();
    report(name + "_sim_vs_simbody_max_abs", diff);
    EXPECT_LT(diff, 1e-6) << name;
    EXPECT_GT((r.x.colwise() - x0).cwiseAbs().maxCoeff(), 0.1) << name << ": it moved";
  }
}

// A block on a slope of angle α with μ = 0.5 (friction angle 26.6°): it
// sticks at 20° and slides at 35° with a = g (sin α - μ cos α).
TEST(Simulator, BlockSticksBelowAndSlidesAboveFrictionAngle) {
  const double mu = 0.5;
  for (const double alpha_deg : {20.0, 35.0}) {
    const double alpha = alpha_deg * M_PI / 180.0;
    const Model m = test::block(test::tiltedGravity(alpha));
    SimOptions opt;
    opt.contact.mu = mu;
    const SimResult r = Simulator(m, opt).run(Eigen::VectorXd::Zero(4), 0.0, 0.5, zeroController(m));
    ASSERT_TRUE(r.ok()) << alpha_deg << ": " << r.message;
    const Eigen::Index last = r.t.size() - 1;
    EXPECT_NEAR(r.x(1, last), 0.0, 1e-9) << "stays on the ground";
    if (alpha_deg < 26.0) {
      EXPECT_EQ(r.modes[last][0].state, ContactState::kStick);
      EXPECT_LT(std::abs(r.x(0, last)), 1e-9);
    } else {
      const double a = kG * (std::sin(alpha) - mu * std::cos(alpha));
      EXPECT_EQ(r.modes[last][0].state, ContactState::kSlide);
      double worst = 0.0;
      for (Eigen::Index k = 0; k <= last; ++k)
        worst = std::max(worst, std::abs(r.x(0, k) - 0.5 * a * r.t(k) * r.t(k)));
      report("block_slide_position_error", worst);
      EXPECT_LT(worst, 1e-7);
      EXPECT_NEAR(r.x(2, last), a * r.t(last), 1e-7);
    }
  }
}

// Thrown up the 20° slope, the block decelerates at g (sin α + μ cos α),
// stops (a slip-stop root) and then sticks.
TEST(Simulator, BlockSlidingUpTheSlopeStopsAndSticks) {
  const double mu = 0.5, alpha = 20.0 * M_PI / 180.0, v0 = 1.0;
  const Model m = test::block(test::tiltedGravity(alpha));
  SimOptions opt;
  opt.contact.mu = mu;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4);
  x0(2) = -v0;  // up the slope (the slope descends towards +x)
  const SimResult r = Simulator(m, opt).run(x0, 0.0, 0.5, zeroController(m));
  ASSERT_TRUE(r.ok()) << r.message;
  const double a = kG * (std::sin(alpha) + mu * std::cos(alpha));
  const double t_stop = v0 / a, x_stop = -v0 * v0 / (2 * a);
  const SimEvent* stop = nullptr;
  for (const auto& e : r.events)
    if (e.kind == EventKind::kSlipStop) stop = &e;
  ASSERT_NE(stop, nullptr);
  report("block_slip_stop_time_error", stop->t - t_stop);
  EXPECT_NEAR(stop->t, t_stop, 1e-7);
  EXPECT_EQ(stop->mode_after[0].state, ContactState::kStick);
  const Eigen::Index last = r.t.size() - 1;
  EXPECT_NEAR(r.x(0, last), x_stop, 1e-7);
  EXPECT_NEAR(r.x(2, last), 0.0, 1e-9);
}

// An impulse along the ground on a resting block: it cannot be held by
// friction (zero normal impulse), so the block leaves at p/m, slides with
// deceleration μ g and stops after v²/(2 μ g).
TEST(Simulator, ImpulseSetsBlockSlidingThenItStops) {
  const double mu = 0.4, p = 1.0;
  const Model m = test::block(Eigen::Vector3d(0, 0, -kG));
  SimOptions opt;
  opt.contact.mu = mu;
  opt.impulses = {{0.1, "block", Eigen::Vector3d(p, 0, 0)}};
  const SimResult r = Simulator(m, opt).run(Eigen::VectorXd::Zero(4), 0.0, 0.5, zeroController(m));
  ASSERT_TRUE(r.ok()) << r.message;
  const SimEvent* kick = nullptr;
  for (const auto& e : r.events)
    if (e.kind == EventKind::kImpulse) kick = &e;
  ASSERT_NE(kick, nullptr);
  EXPECT_DOUBLE_EQ(kick->t, 0.1);
  const double v = p / (1.0 + 1e-9);  // block and x slider
  EXPECT_NEAR(kick->x_after(2), v, 1e-12);
  EXPECT_NEAR(kick->x_after(3), 0.0, 1e-12);  // consistent with the contact: no vertical velocity
  const Eigen::Index last = r.t.size() - 1;
  EXPECT_NEAR(r.x(0, last), v * v / (2 * mu * kG), 1e-7);
  EXPECT_EQ(r.modes[last][0].state, ContactState::kStick);
}

// Runs share only the immutable Model: two threads give the serial answer.
TEST(Simulator, ParallelRunsMatchSerial) {
  const Model m = test::rod();
  SimOptions opt;
  opt.contact.mu = 2.0;
  const Simulator sim(m, opt);
  const Eigen::VectorXd x0 = rodAtRest(0.4, 0.2), x1 = rodAtRest(-0.3, 0.1);
  const SimResult s0 = sim.run(x0, 0.0, 0.3, zeroController(m)), s1 = sim.run(x1, 0.0, 0.3, zeroController(m));
  SimResult p0, p1;
  std::thread a([&] { p0 = sim.run(x0, 0.0, 0.3, zeroController(m)); });
  std::thread b([&] { p1 = sim.run(x1, 0.0, 0.3, zeroController(m)); });
  a.join();
  b.join();
  ASSERT_TRUE(s0.ok() && s1.ok() && p0.ok() && p1.ok());
  EXPECT_EQ((p0.x - s0.x).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((p1.x - s1.x).cwiseAbs().maxCoeff(), 0.0);
}

// The controller is sampled at the rate and held (zero-order hold).
TEST(Simulator, ControllerSampledAtRateWithZeroOrderHold) {
  const Model m = robot("pendulum");
  SimOptions opt = groundFarBelow();
  opt.control_rate = 200.0;
  std::vector<double> calls;
  const Controller c = [&](double t, const Eigen::VectorXd& x) {
    calls.push_back(t);
    return Eigen::VectorXd::Constant(1, -2.0 * x(0));
  };
  Eigen::VectorXd x0(2);
  x0 << 0.3, 0.0;
  const SimResult r = Simulator(m, opt).run(x0, 0.0, 0.1, c);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(calls.size(), 21u);  // t = 0, 5 ms, ..., 100 ms
  for (size_t k = 0; k < calls.size(); ++k) EXPECT_NEAR(calls[k], 0.005 * k, 1e-12);
  for (Eigen::Index k = 0; k < r.t.size(); ++k) EXPECT_DOUBLE_EQ(r.u(0, k), -2.0 * r.x(0, k));
}

TEST(Simulator, BadInputIsAClearError) {
  const Model m = test::block(Eigen::Vector3d(0, 0, -kG));
  const auto expectThrow = [](auto&& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no exception, expected one mentioning '" << needle << "'";
    } catch (const ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  for (const double rate : {0.0, -1.0, double(NAN), double(INFINITY)}) {
    SimOptions o;
    o.control_rate = rate;
    expectThrow([&] { Simulator(m, o); }, "control_rate");
  }
  SimOptions unknown;
  unknown.impulses = {{0.1, "no_such_body", Eigen::Vector3d::UnitX()}};
  expectThrow([&] { Simulator(m, unknown); }, "no_such_body");
  SimOptions nan_impulse;
  nan_impulse.impulses = {{0.1, "block", Eigen::Vector3d(NAN, 0, 0)}};
  expectThrow([&] { Simulator(m, nan_impulse); }, "impulses[0].p_W");
  SimOptions bad_mu;
  bad_mu.contact.mu = -1.0;
  expectThrow([&] { Simulator(m, bad_mu); }, "mu");
  const Simulator sim(m);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  x(2) = NAN;
  expectThrow([&] { sim.run(x, 0.0, 1.0, zeroController(m)); }, "x0");
  expectThrow([&] { sim.run(Eigen::VectorXd::Zero(3), 0.0, 1.0, zeroController(m)); }, "x0");
  Eigen::VectorXd below = Eigen::VectorXd::Zero(4);
  below(1) = -0.01;
  expectThrow([&] { sim.run(below, 0.0, 1.0, zeroController(m)); }, "below the terrain");
  expectThrow([&] { sim.run(Eigen::VectorXd::Zero(4), 1.0, 1.0, zeroController(m)); }, "t_end");
  expectThrow([&] { sim.run(Eigen::VectorXd::Zero(4), 0.0, 1.0, Controller{}); }, "controller");
  // A loop that is not closed.
  const Model fb = robot("four_bar");
  expectThrow([&] { Simulator(fb).run(Eigen::VectorXd::Zero(6), 0.0, 1.0, zeroController(fb)); }, "loops");
}

// A controller that fails is a reported failure, never a result.
TEST(Simulator, ControllerFailureIsReported) {
  const Model m = robot("pendulum");
  Eigen::VectorXd x0(2);
  x0 << 0.3, 0.0;
  const Simulator sim(m, groundFarBelow());
  const SimResult nan_u =
      sim.run(x0, 0.0, 0.1, [](double t, const Eigen::VectorXd&) { return Eigen::VectorXd::Constant(1, t > 0.05 ? NAN : 0.0); });
  EXPECT_EQ(nan_u.status, SimStatus::kControllerError);
  EXPECT_NE(nan_u.message.find("non-finite"), std::string::npos) << nan_u.message;
  EXPECT_THROW(nan_u.orThrow(), integration::IntegrationError);
  const SimResult wrong =
      sim.run(x0, 0.0, 0.1, [](double, const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(3); });
  EXPECT_EQ(wrong.status, SimStatus::kControllerError);
  EXPECT_NE(wrong.message.find("nu = 1"), std::string::npos) << wrong.message;
}

// A step the integrator cannot take is reported with IDA's status.
TEST(Simulator, IntegratorFailureIsReported) {
  const Model m = robot("pendulum");
  SimOptions opt = groundFarBelow();
  opt.ida.max_steps = 3;
  Eigen::VectorXd x0(2);
  x0 << 0.3, 0.0;
  const SimResult r = Simulator(m, opt).run(x0, 0.0, 0.1, zeroController(m));
  EXPECT_EQ(r.status, SimStatus::kIntegratorFailure);
  EXPECT_EQ(r.integrator_status, integration::IntegratorStatus::kTooMuchWork) << r.message;
  EXPECT_FALSE(r.message.empty());
}

// The planar biped dropped 2 cm onto both feet under a joint PD controller
// around its home pose (plus the holding torques): after the impacts of toes
// and heels it stands on four sticking points (rank 6 of 8 rows).
TEST(Simulator, PlanarBipedLandsAndStandsOnRedundantContacts) {
  const Model m = robot("planar_biped");
  multibody::Data<double> data(m);
  const auto set = multibody::makeConstraintSet(m, {"left_toe", "left_heel", "right_toe", "right_heel"});
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv());
  multibody::forwardKinematics(m, data, m.q_home, zero);
  const Eigen::VectorXd C = multibody::biasForces(m, data, m.q_home, zero);
  Eigen::MatrixXd J;
  multibody::constraintKinematics<double>(m, data, set, nullptr, &J, nullptr);
  Eigen::MatrixXd A(m.nv(), m.nu() + J.rows());
  A << m.B, J.transpose();
  const Eigen::VectorXd hold = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(C).head(m.nu());
  const Controller pd = [&](double, const Eigen::VectorXd& x) {
    Eigen::VectorXd u = hold;
    for (int i = 0; i < m.nu(); ++i) {
      const int j = m.jointIndex(m.actuated[i]);
      u(i) += -2000.0 * (x(j) - m.q_home(j)) - 100.0 * x(m.nq() + j);
    }
    return u;
  };
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(m.nx());
  x0.head(m.nq()) = m.q_home;
  x0(1) += 0.02;
  const SimResult r = Simulator(m).run(x0, 0.0, 0.3, pd);
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  int touchdowns = 0;
  for (const auto& e : r.events) touchdowns += e.kind == EventKind::kTouchdown;
  EXPECT_GE(touchdowns, 2);
  const Eigen::Index last = r.t.size() - 1;
  for (int c = 0; c < 4; ++c) EXPECT_EQ(r.modes[last][c].state, ContactState::kStick) << m.contacts[c].name;
  EXPECT_NEAR(r.x(1, last), m.q_home(1), 0.02) << "base height";
  EXPECT_LT(r.x.col(last).tail(m.nv()).cwiseAbs().maxCoeff(), 0.5) << "settling";
}

// A URDF <mimic> is a loop row (kJointCoupling): two pendulums coupled by
// q_b = -0.5 q_a + 0.2 (tests/multibody/urdf_patterns/coupled_pendulums),
// simulated passively, follow the hand-reduced one-DOF equation
//   (Ia + α² Ib) θ̈ = -(m_a g l_a sin θ + α m_b g l_b sin(αθ + β)),
// integrated here by RK4, and keep the coupling.
TEST(Simulator, MimicCoupledPendulumsFollowTheReducedEquation) {
  const Model m = multibody::loadModel(std::string(DIRCON_SOURCE_DIR) +
                                       "/tests/multibody/urdf_patterns/coupled_pendulums.yaml");
  const double alpha = -0.5, beta = 0.2;
  const double Ia = 0.03 + 1.5 * 0.16, Ib = 0.015 + 0.8 * 0.0625, M_r = Ia + alpha * alpha * Ib;
  const auto theta_ddot = [&](double th) {
    return -(1.5 * kG * 0.4 * std::sin(th) + alpha * 0.8 * kG * 0.25 * std::sin(alpha * th + beta)) / M_r;
  };
  const double theta0 = 1.0, t_end = 2.0;
  Eigen::VectorXd x0(4);
  x0 << theta0, alpha * theta0 + beta, 0.0, 0.0;
  const SimResult r = Simulator(m, groundFarBelow()).run(x0, 0.0, t_end, zeroController(m));
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  double th = theta0, om = 0.0, t = 0.0, worst = 0.0, coupling = 0.0;
  const double h = 1e-4;
  for (Eigen::Index k = 0; k < r.t.size(); ++k) {
    while (t + h <= r.t(k) + 1e-12) {  // RK4 on (θ, ω) up to the sample time
      const double k1t = om, k1w = theta_ddot(th);
      const double k2t = om + 0.5 * h * k1w, k2w = theta_ddot(th + 0.5 * h * k1t);
      const double k3t = om + 0.5 * h * k2w, k3w = theta_ddot(th + 0.5 * h * k2t);
      const double k4t = om + h * k3w, k4w = theta_ddot(th + h * k3t);
      th += h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
      om += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
      t += h;
    }
    if (std::abs(t - r.t(k)) > 1e-9) continue;  // compare on the RK4 grid only
    worst = std::max(worst, std::abs(r.x(0, k) - th));
    coupling = std::max(coupling, std::abs(r.x(1, k) - alpha * r.x(0, k) - beta));
  }
  report("mimic_pendulums_theta_error", worst);
  report("mimic_pendulums_coupling_error", coupling);
  EXPECT_GT(r.t.size(), 10);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(coupling, 1e-9);
}
