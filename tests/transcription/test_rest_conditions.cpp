// Knots at rest and in static equilibrium (ModeSpec::start_rest / end_rest)
// and the total-duration bound (Transcription::addDurationBound): layout,
// exact derivatives (central differences), a solve with a known answer, and
// bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "transcription/manifold_check.h"
#include "transcription/transcription.h"
#include "hybrid_systems.h"
#include "nlp_checks.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;

namespace {

bool hasBinding(const Problem& p, const std::string& label) {
  for (const Binding& b : p.constraints())
    if (b.label == label) return true;
  return false;
}

/// The box drop (flight, then standing on the foot), ending as asked.
std::vector<ModeSpec> drop(Rest end) {
  auto modes = dircon::testing::footDropModes(5);
  modes[1].end_rest = end;
  return modes;
}

}  // namespace

TEST(RestConditions, AtRestFixesVelocityAndStaticReplacesTheAccelerationRows) {
  const mb::Model model = dircon::testing::boxWithLeg();
  const int n = model.nv();
  for (Rest rest : {Rest::kFree, Rest::kAtRest, Rest::kStatic}) {
    Transcription tr(model, drop(rest), {});
    const ModeLayout& L = tr.layout(1);
    const int last = L.K - 1;
    const std::string k = "[" + std::to_string(last) + "]";
    const Eigen::VectorXd lo = tr.problem().variableLower().segment(L.x[last] + n, n);
    const Eigen::VectorXd hi = tr.problem().variableUpper().segment(L.x[last] + n, n);
    if (rest == Rest::kFree) {
      EXPECT_TRUE(std::isinf(lo(0)) && std::isinf(hi(0)));
    } else {
      EXPECT_EQ(lo, Eigen::VectorXd::Zero(n));
      EXPECT_EQ(hi, Eigen::VectorXd::Zero(n));
    }
    // v = 0 implies J v = 0, and f̄ = 0 implies α = J̇v + J f̄ = 0: neither is imposed again.
    EXPECT_EQ(hasBinding(tr.problem(), "stand.manifold_velocity" + k), rest == Rest::kFree);
    EXPECT_EQ(hasBinding(tr.problem(), "stand.manifold_acceleration" + k), rest != Rest::kStatic);
    EXPECT_EQ(hasBinding(tr.problem(), "stand.static_equilibrium" + k), rest == Rest::kStatic);
    EXPECT_TRUE(hasBinding(tr.problem(), "stand.manifold_velocity[1]"));  // interior knots keep theirs
  }
  // At the start of a mode, too.
  auto modes = drop(Rest::kFree);
  modes[0].start_rest = Rest::kStatic;
  Transcription tr(model, modes, {});
  EXPECT_TRUE(hasBinding(tr.problem(), "flight.static_equilibrium[0]"));
  EXPECT_EQ(tr.problem().variableUpper().segment(tr.layout(0).x[0] + n, n), Eigen::VectorXd::Zero(n));
}

TEST(RestConditions, StaticEquilibriumAndDurationDerivativesMatchCentralDifferences) {
  const mb::Model model = dircon::testing::boxWithLeg();
  auto modes = drop(Rest::kStatic);
  modes[0].start_rest = Rest::kStatic;
  modes[1].free_time_step = true;
  Transcription tr(model, modes, {});
  tr.addDurationBound(0.1, 2.0);
  const Eigen::VectorXd z = dircon::testing::randomPoint(tr.problem(), 5);
  const auto m = dircon::testing::compareWithCentralDifferences(tr.problem(), z,
                                                                dircon::testing::denseJacobian(tr.problem(), z));
  EXPECT_LT(m.worst, 1e-6) << "worst at " << m.where;
  // The term alone: f̄ = H⁻¹(Bu + Jᵀλ − C) against central differences, and a
  // wrong Jacobian entry is detected by the same comparison.
  StaticEquilibrium still(model, tr.layout(1).set);
  const Eigen::VectorXd zl = Eigen::VectorXd::LinSpaced(still.vars(), -0.4, 0.7);
  EXPECT_LT(dircon::testing::termJacobianMismatch(still, zl), 1e-7);
  EXPECT_EQ(still.rows(), model.nv());
}

/// The box dropped from 0.8 m onto its foot, ending as `end` asks: the
/// solved last knot of the stand mode (x, u, λ) and its f̄ (eq. 2).
struct LandedBox {
  ModeTrajectory stand;
  Eigen::VectorXd last, fbar;
};

LandedBox landBox(const mb::Model& model, Rest end, double vx0 = 0.0) {
  Transcription tr(model, drop(end), {});
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(8);
  x0.head(4) << 0.0, 0.8, 0.0, 0.0;
  x0(4) = vx0;
  tr.fixState(0, 0, x0);
  tr.addEffortCost(Eigen::VectorXd::Ones(model.nu()));
  tr.addForceRegularization(1e-6);
  IpoptOptions ipopt;
  ipopt.bound_relax_factor = 0.0;  // keep v = 0 exact at the rest knot
  ManifoldCheck check;
  const SolveResult r = solveAndCheck(tr, ipopt, {}, &check);
  EXPECT_TRUE(isSuccess(r.status)) << (end == Rest::kStatic ? "static: " : "at rest: ") << r.message;
  EXPECT_TRUE(check.knots_ok()) << check.summary();
  LandedBox out{tr.extract(1, r.z), {}, {}};
  const int last = static_cast<int>(out.stand.t.size()) - 1;
  out.last = (Eigen::VectorXd(8 + model.nu() + 2) << out.stand.x.col(last), out.stand.u.col(last),
              out.stand.lambda.col(last))
                 .finished();
  StaticEquilibrium(model, tr.layout(1).set).evaluate(out.last, out.fbar, nullptr);
  return out;
}

TEST(RestConditions, BoxLandsAndEndsInStaticEquilibrium) {
  // Known answer: at the static last knot the box stands still on its foot
  // with λ_z = M g, λ_x = 0, and no input (the leg is vertical under the COM).
  const mb::Model model = dircon::testing::boxWithLeg();
  const LandedBox b = landBox(model, Rest::kStatic);
  EXPECT_EQ(b.last.segment(4, 4), Eigen::Vector4d::Zero());
  EXPECT_NEAR(b.last(8 + model.nu() + 1), model.totalMass() * 9.81, 1e-5);
  EXPECT_NEAR(b.last(8 + model.nu()), 0.0, 1e-6);
  EXPECT_LT(b.fbar.cwiseAbs().maxCoeff(), 1e-6);
}

// The halt's end (issue 18): at rest only (v = 0) is "at rest for an
// instant": the box thrown forward at 0.3 m/s lands and, with Rest::kAtRest,
// ends with v = 0 but still accelerating, which kStatic removes.
TEST(RestConditions, AtRestAloneLeavesAnAccelerationThatStaticRemoves) {
  const mb::Model model = dircon::testing::boxWithLeg();
  const LandedBox at_rest = landBox(model, Rest::kAtRest, 0.3);
  EXPECT_EQ(at_rest.last.segment(4, 4), Eigen::Vector4d::Zero());
  EXPECT_GT(at_rest.fbar.cwiseAbs().maxCoeff(), 0.1) << at_rest.fbar.transpose();
  const LandedBox still = landBox(model, Rest::kStatic, 0.3);
  EXPECT_EQ(still.last.segment(4, 4), Eigen::Vector4d::Zero());
  EXPECT_LT(still.fbar.cwiseAbs().maxCoeff(), 1e-6) << still.fbar.transpose();
}

TEST(RestConditions, DurationBoundIsTheSumOfTheStepsAndRefusesBadBounds) {
  const mb::Model model = dircon::testing::boxWithLeg();
  auto modes = drop(Rest::kFree);  // flight: free h, 4 segments; stand: fixed h = 0.05, 4 segments
  Transcription tr(model, modes, {});
  tr.addDurationBound(0.3, 0.6);
  const Binding& b = tr.problem().constraints().back();
  ASSERT_EQ(b.label, "duration");
  Eigen::VectorXd z = tr.problem().initialGuess(), g;
  z(tr.layout(0).h) = 0.07;
  tr.problem().constraints(z, g);
  EXPECT_NEAR(g(b.row_start), 4 * 0.07, 1e-15);
  EXPECT_NEAR(b.lower(0), 0.3 - 4 * 0.05, 1e-15);  // the fixed mode's duration moves the bounds
  EXPECT_NEAR(b.upper(0), 0.6 - 4 * 0.05, 1e-15);
  EXPECT_THROW(tr.addDurationBound(0.6, 0.3), dircon::ArgumentError);
  EXPECT_THROW(tr.addDurationBound(std::nan(""), 0.3), dircon::ArgumentError);
  for (auto& m : modes) m.free_time_step = false;
  Transcription fixed(model, modes, {});
  EXPECT_THROW(fixed.addDurationBound(1.0, 2.0), dircon::ArgumentError);  // 0.4 s, all fixed
  EXPECT_NO_THROW(fixed.addDurationBound(0.0, 1.0));
}
