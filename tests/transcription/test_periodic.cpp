// Periodic cycles (periodic.h): every row of x_0 = M x_end imposed, the rows
// at x_0 it implies left out, and the post-solve check of every row
// (manifold_check.h); and planTrajectory's size check (issue 18).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "transcription/manifold_check.h"
#include "transcription/periodic.h"
#include "transcription/plan_trajectory.h"
#include "transcription/transcription.h"
#include "hybrid_systems.h"

using namespace dircon::transcription;
using namespace dircon::nlp;
namespace mb = dircon::multibody;

namespace {

mb::Model planarBiped() { return mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/planar_biped/model.yaml"); }

}  // namespace

TEST(Periodicity, EveryPeriodicityRowIsImposedAndChecked) {
  // Issue 18: the rows of x_0 = M x_end that the contact constraints imply at
  // the nominal pose are implied there only to first order. Away from it the
  // feet-on-ground rows at x_0 have a second solution (the rear leg's other
  // IK branch, foot x free): a cadence-bounded walk ended with the right knee
  // at 0.414 rad and started with the left knee at 0.232, both feet flat, with
  // every imposed row satisfied (step length 0.148 m against an advance of
  // 0.224 m per step). So every periodicity row is imposed, the implied rows
  // at x_0 are the ones left out, and the post-solve check sees every row.
  const mb::Model model = planarBiped();
  const int n = model.nq();
  Transcription tr(model, dircon::testing::bipedStepModes(model), {});
  addPeriodicity(tr, *model.mirror, {"base_x"});
  const Binding& periodic = tr.problem().constraints().back();
  ASSERT_EQ(periodic.label, "periodicity");
  EXPECT_EQ(periodic.term->rows(), 2 * n - 1);
  ASSERT_TRUE(tr.periodicity().has_value());
  // A periodic pair (x_end at the nominal pose, x_0 its mirror a stride back),
  // then each row of x_0 changed in turn: the imposed rows and the check see it.
  Eigen::VectorXd z = tr.problem().initialGuess();
  const ModeLayout& first = tr.layout(0);
  const ModeLayout& last = tr.layout(2);
  Eigen::VectorXd x_end = Eigen::VectorXd::Zero(2 * n);
  x_end.head(n) = model.q_home;
  x_end.tail(n).setLinSpaced(-0.3, 0.4);
  z.segment(last.x[last.K - 1], 2 * n) = x_end;
  Eigen::VectorXd x0 = model.mirror->apply(x_end);
  const int base_x = model.jointIndex("base_x");
  x0(base_x) -= 0.4;
  z.segment(first.x[0], 2 * n) = x0;
  const std::vector<std::string> names = model.coordinateNames();
  Eigen::VectorXd g;
  tr.problem().constraints(z, g);
  EXPECT_LT(g.segment(periodic.row_start, periodic.term->rows()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(checkManifold(tr, z).periodic_residual, 1e-15);
  for (int r = 0; r < 2 * n; ++r) {
    if (r == base_x) continue;
    Eigen::VectorXd zr = z;
    zr(first.x[0] + r) += 1e-3;
    tr.problem().constraints(zr, g);
    const std::string row = (r < n ? "q[" : "v[") + names[r % n] + "]";
    EXPECT_NEAR(g.segment(periodic.row_start, periodic.term->rows()).cwiseAbs().maxCoeff(), 1e-3, 1e-12)
        << "periodicity row " << row << " not imposed";
    const ManifoldCheck c = checkManifold(tr, zr);
    EXPECT_TRUE(c.checked_periodic);
    EXPECT_NEAR(c.periodic_residual, 1e-3, 1e-12) << row;
    EXPECT_EQ(c.periodic_worst, "x_0 - M x_end row " + row);
    EXPECT_FALSE(c.periodic_ok());
  }
  // What is left out instead: at x_0 the feet's normal rows and J v (double
  // support at both ends: 4 + 6 rows) are implied by periodicity and the same
  // rows at x_end; the anchor-defining tangential rows stay.
  const std::string mode0 = tr.modeSpec(0).name + ".";
  auto rowsOf = [&](const std::string& label) {
    for (const Binding& b : tr.problem().constraints())
      if (b.label == label) return b.term->rows();
    return -1;
  };
  EXPECT_EQ(rowsOf(mode0 + "manifold_position[1]") - rowsOf(mode0 + "manifold_position[0]"), 4);
  EXPECT_EQ(rowsOf(mode0 + "manifold_velocity[1]"), 6);
  EXPECT_EQ(rowsOf(mode0 + "manifold_velocity[0]"), -1) << "all of J v at x_0 is implied: the binding goes";
}

TEST(Periodicity, NotPeriodicIsItsOwnStatus) {
  ManifoldCheck c;
  c.knot_tol_used = 1e-6;
  c.gamma_tol_used = 0.1;
  c.periodic_tol_used = 1e-6;
  c.colloc_bound = 1e-6;
  c.checked_periodic = true;
  c.periodic_residual = 0.18;  // the cadence-bounded walk's rear knee
  EXPECT_EQ(applyCheck(SolverStatus::kSolved, c), SolverStatus::kNotPeriodic);
  EXPECT_EQ(applyCheck(SolverStatus::kMaxIterations, c), SolverStatus::kMaxIterations);
  EXPECT_EQ(toString(SolverStatus::kNotPeriodic), "solved_but_not_periodic");
  c.knot_residual = 1e-3;  // a knot row first
  EXPECT_EQ(applyCheck(SolverStatus::kSolved, c), SolverStatus::kConstraintViolated);
  c.knot_residual = 0.0;
  c.periodic_residual = 1e-7;
  EXPECT_EQ(applyCheck(SolverStatus::kSolved, c), SolverStatus::kSolved);
}

TEST(PlanTrajectory, PlanTrajectoryRefusesADecisionVectorOfTheWrongSize) {
  const mb::Model model = planarBiped();
  Transcription tr(model, dircon::testing::bipedStepModes(model), {});
  const Eigen::VectorXd z = tr.problem().initialGuess();
  EXPECT_NO_THROW(planTrajectory(tr, z));
  for (const Eigen::Index size : {z.size() - 1, z.size() + 1, Eigen::Index(0)}) {
    try {
      planTrajectory(tr, Eigen::VectorXd::Zero(size));
      ADD_FAILURE() << "a z of size " << size << " was accepted";
    } catch (const dircon::ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("planTrajectory"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::to_string(z.size())), std::string::npos) << e.what();
    }
  }
}
