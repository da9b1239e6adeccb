// The between-knot audit (trajectory/audit.h) on hand-made plans of
// robots/box_with_leg whose violations are known in closed form, and the
// terrain's signed distance to the step as a solid (multibody/terrain.h).
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "multibody/model.h"
#include "trajectory/audit.h"

using namespace dircon;
using namespace dircon::trajectory;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

multibody::Model boxWithLeg() {
  return multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/box_with_leg/model.yaml");
}

/// A one-segment mode over t in [0, 1] from knot states x0, x1 with slopes xd0, xd1.
Mode mode(const std::string& name, std::vector<std::string> contacts, const VectorXd& x0, const VectorXd& x1,
          const VectorXd& xd0, const VectorXd& xd1, const VectorXd& force, int nu) {
  const VectorXd t = Eigen::Vector2d(0.0, 1.0);
  MatrixXd X(x0.size(), 2), XD(x0.size(), 2), F(force.size(), 2);
  X << x0, x1;
  XD << xd0, xd1;
  F << force, force;
  return Mode{name, std::move(contacts), CubicHermiteSpline(t, X, XD), FirstOrderHold(t, MatrixXd::Zero(nu, 2)),
              FirstOrderHold(t, F), t};
}

const AuditWorst& worst(const PlanAudit& a, AuditCheck c) { return a.of(c); }

}  // namespace

TEST(Terrain, SignedDistanceTreatsTheStepAsASolidBox) {
  const auto up = multibody::Terrain::step(1.0, 0.2);
  EXPECT_NEAR(up.signedDistance({1.05, 0, 0.1}), -0.05, 1e-15);  // inside, nearer the riser than the top
  EXPECT_NEAR(up.gap<double>(Eigen::Vector3d(1.05, 0, 0.1)), -0.1, 1e-15);  // the vertical gap says 0.1
  EXPECT_NEAR(up.signedDistance({1.5, 0, 0.15}), -0.05, 1e-15);  // inside, nearer the top
  EXPECT_NEAR(up.signedDistance({1.5, 0, -0.1}), -0.3, 1e-15);   // below the ground under the step
  EXPECT_NEAR(up.signedDistance({0.9, 0, 0.25}), std::hypot(0.1, 0.05), 1e-15);  // beside the top edge
  EXPECT_NEAR(up.signedDistance({0.9, 0, 0.1}), 0.1, 1e-15);   // as far from the riser as from the ground
  EXPECT_NEAR(up.signedDistance({0.95, 0, 0.1}), 0.05, 1e-15);  // nearer the riser
  EXPECT_NEAR(up.signedDistance({0.5, 0, -0.02}), -0.02, 1e-15);
  EXPECT_NEAR(up.signedDistance({1.2, 0, 0.3}), 0.1, 1e-15);
  const auto down = multibody::Terrain::step(1.0, -0.2);  // the high side is x < 1
  EXPECT_NEAR(down.signedDistance({0.95, 0, -0.1}), -0.05, 1e-15);
  EXPECT_NEAR(down.signedDistance({1.1, 0, -0.1}), std::hypot(0.1, 0.0), 1e-15);
  EXPECT_NEAR(multibody::Terrain::flat(0.1).signedDistance({3, 4, 0.05}), -0.05, 1e-15);
}

TEST(Audit, FindsTheDipPastTheLimitsAndTheSpeedBetweenClearKnots) {
  const multibody::Model model = boxWithLeg();
  const int n = model.nq(), bx = model.jointIndex("base_x"), bz = model.jointIndex("base_z"),
            hip = model.jointIndex("hip");
  VectorXd x0 = VectorXd::Zero(2 * n), x1 = x0, xd0 = x0, xd1 = x0;
  x0(bz) = x1(bz) = 0.45;  // corners 0.25 m up at both knots, foot higher (hip 1.5)
  x0(hip) = 1.5;
  x1(hip) = 2.1;            // 0.1 rad past the URDF's upper limit 2 at t = 1
  x1(bx) = 0.1;             // 0.05 m past coordinate bound [0, 0.05]
  xd0(bz) = -4.0;           // z(0.5) = 0.45 + (1/8)(-4 - 4) = -0.55: the corners 0.75 m deep
  xd1(bz) = 4.0;
  x0(n + hip) = x1(n + hip) = 15.0;  // |v| = 15 against the limit 10
  const Trajectory plan(model.name, n, model.nu(), {mode("flight", {}, x0, x1, xd0, xd1, VectorXd(), model.nu())});
  AuditOptions o;
  o.coordinate_bounds[bx] = {0.0, 0.05};
  const PlanAudit a = auditPlan(model, plan, o);
  EXPECT_EQ(a.samples, 41);
  const AuditWorst& pen = worst(a, AuditCheck::kPenetration);
  EXPECT_NEAR(pen.value, 0.75, 1e-12);
  EXPECT_EQ(pen.mode, "flight");
  EXPECT_EQ(pen.segment, 0);
  EXPECT_DOUBLE_EQ(pen.t, 0.5);
  EXPECT_NE(pen.what.find("corner"), std::string::npos) << pen.what;
  EXPECT_NEAR(worst(a, AuditCheck::kJointLimits).value, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(worst(a, AuditCheck::kJointLimits).t, 1.0);
  EXPECT_NE(worst(a, AuditCheck::kJointLimits).what.find("hip"), std::string::npos);
  EXPECT_NEAR(worst(a, AuditCheck::kCoordinateBounds).value, 0.05, 1e-12);
  EXPECT_NEAR(worst(a, AuditCheck::kVelocityLimits).value, 0.5, 1e-12);
  EXPECT_EQ(worst(a, AuditCheck::kFriction).value, 0.0);
  EXPECT_EQ(worst(a, AuditCheck::kStanceDrift).value, 0.0);
  EXPECT_FALSE(a.ok());
  EXPECT_EQ(a.firstFailure(), static_cast<int>(AuditCheck::kPenetration));
  // One sample interval per segment still sees the collocation point if the
  // spline has it as a breakpoint; without it, only the knots: clear.
  o.samples_per_segment = 1;
  EXPECT_EQ(auditPlan(model, plan, o).of(AuditCheck::kPenetration).value, 0.0);
  o.samples_per_segment = 0;
  EXPECT_THROW(auditPlan(model, plan, o), ArgumentError);
}

TEST(Audit, NetForcePerBodyOutsideTheConeAndMovingStanceContacts) {
  const multibody::Model model = boxWithLeg();
  const int n = model.nq(), bx = model.jointIndex("base_x"), bz = model.jointIndex("base_z"),
            hip = model.jointIndex("hip");
  VectorXd x = VectorXd::Zero(2 * n), xd = x;
  x(bz) = 0.2;  // corners on the ground
  x(hip) = 1.5;
  x(n + bx) = 1.0;  // sliding at 1 m/s
  xd(bx) = 1.0;
  // Each corner pushes (F_x, F_z) = (10, 10): the box's net force (20, 20),
  // with mu = 0.5 (the least of its corners'), 10 N outside the cone.
  const VectorXd force = Eigen::Vector4d(10.0, 10.0, 10.0, 10.0);
  const Trajectory plan(model.name, n, model.nu(),
                        {mode("stance", {"corner_front", "corner_back"}, x, x + xd, xd, xd, force, model.nu())});
  AuditOptions o;
  o.mu["stance"]["corner_front"] = 0.5;
  o.mu["stance"]["corner_back"] = 0.8;
  const PlanAudit a = auditPlan(model, plan, o);
  EXPECT_NEAR(a.of(AuditCheck::kFriction).value, 10.0, 1e-12);
  EXPECT_NE(a.of(AuditCheck::kFriction).what.find("corner_front+corner_back"), std::string::npos);
  EXPECT_NEAR(a.of(AuditCheck::kStanceDrift).value, 1.0, 1e-12);
  EXPECT_LT(a.of(AuditCheck::kPenetration).value, 1e-12);
  EXPECT_EQ(a.firstFailure(), static_cast<int>(AuditCheck::kFriction));
  // Without a cone only F_n >= 0 is checked: a pull is a violation.
  o.mu.clear();
  EXPECT_EQ(auditPlan(model, plan, o).of(AuditCheck::kFriction).value, 0.0);
  const Trajectory pull(model.name, n, model.nu(),
                        {mode("stance", {"corner_front", "corner_back"}, x, x, xd * 0, xd * 0,
                              Eigen::Vector4d(0.0, -3.0, 0.0, 1.0), model.nu())});
  EXPECT_NEAR(auditPlan(model, pull, o).of(AuditCheck::kFriction).value, 2.0, 1e-12);
}
