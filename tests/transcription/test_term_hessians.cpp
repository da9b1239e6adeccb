// The exact Hessian blocks of the terms (term_hessians.cpp, forward-over-
// forward AD; the quadratic cost's analytic one) against central differences
// of each term's analytic Jacobian (term_jacobians.cpp), for random weights
// at seeded random points: every defect kind with a fixed and a free time
// step, the midpoint and knot acceleration constraints (plain and
// Baumgarte), ψ, φ with an anchor, the acceleration and quadratic costs and
// the friction cones. Then the assembled Lagrangian Hessian of a whole
// transcription (hessian.h) against differences of σ∇f + (∂g/∂z)ᵀλ.
#include <gtest/gtest.h>

#include <random>

#include "transcription/collocation_defect.h"
#include "transcription/collocation_guards.h"
#include "transcription/costs.h"
#include "transcription/friction.h"
#include "nlp/hessian.h"
#include "nlp/ipopt_solver.h"
#include "transcription/manifold_constraints.h"
#include "transcription/transcription.h"
#include "test_systems.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

constexpr unsigned kSeed = 7207;
/// Central differences with steps 1e-6 (1 + |z_j|): truncation ~1e-12 |∂³|,
/// round-off ~1e-10 |∂g|; 1e-6 of the row scale leaves room for both.
constexpr double kTolerance = 1e-6;

/// Σ_r w_r ∇²g_r by central differences of wᵀ ∂g/∂z from Term::evaluate.
MatrixXd differencedHessian(const Term& term, const VectorXd& z, const VectorXd& w) {
  const int nz = static_cast<int>(z.size());
  MatrixXd H(nz, nz);
  VectorXd value;
  MatrixXd jp, jm;
  for (int j = 0; j < nz; ++j) {
    const double eps = 1e-6 * (1.0 + std::abs(z(j)));
    VectorXd zp = z, zm = z;
    zp(j) += eps;
    zm(j) -= eps;
    term.evaluate(zp, value, &jp);
    term.evaluate(zm, value, &jm);
    H.col(j) = (jp - jm).transpose() * w / (2.0 * eps);
  }
  return H;
}

/// Worst error relative to each row's largest reference entry (floored at
/// 1e-6 of the whole matrix's and at 1e-12, for all-but-zero rows).
struct Mismatch {
  double worst = 0.0;
  int row = -1, col = -1;
};

Mismatch compare(const MatrixXd& H, const MatrixXd& ref) {
  Mismatch m;
  if (H.rows() != ref.rows() || H.cols() != ref.cols()) {
    m.worst = std::numeric_limits<double>::infinity();
    return m;
  }
  const double global = ref.size() ? ref.cwiseAbs().maxCoeff() : 0.0;
  for (int i = 0; i < ref.rows(); ++i) {
    const double s = std::max({ref.row(i).cwiseAbs().maxCoeff(), 1e-6 * global, 1e-12});
    for (int j = 0; j < ref.cols(); ++j) {
      const double e = std::abs(H(i, j) - ref(i, j)) / s;
      if (e > m.worst) m = {e, i, j};
    }
  }
  return m;
}

VectorXd randomWeights(int rows, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  VectorXd w(rows);
  for (int i = 0; i < rows; ++i) w(i) = g(rng);
  return w;
}

/// The term's Hessian block for random weights against differences; returns the mismatch.
Mismatch checkTerm(const Term& term, const VectorXd& z, std::mt19937& rng, const std::string& what) {
  EXPECT_EQ(z.size(), term.vars()) << what;
  const VectorXd w = randomWeights(term.rows(), rng);
  MatrixXd H;
  term.hessian(z, w, H);
  EXPECT_EQ(H.rows(), term.vars()) << what;
  EXPECT_EQ(H.cols(), term.vars()) << what;
  EXPECT_LE((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + H.cwiseAbs().maxCoeff())) << what;
  const Mismatch m = compare(H, differencedHessian(term, z, w));
  std::cout << what << ": worst relative error " << m.worst << "\n";
  EXPECT_LT(m.worst, kTolerance) << what << ": worst at (" << m.row << ", " << m.col << ")";
  return m;
}

struct RobotCase {
  std::string name;
  mb::Model model;
  mb::ConstraintSet set;
  int n = 0, m = 0, d = 0;
};

/// Small robots with every constraint kind: point contacts on a floating
/// base (the box with a leg), a loop (four-bar) and a pin (maximal pendulum).
std::vector<RobotCase> robots() {
  std::vector<RobotCase> out;
  auto add = [&](std::string name, mb::Model model, std::vector<std::string> contacts) {
    RobotCase s;
    s.name = std::move(name);
    s.model = std::move(model);
    s.set = mb::makeConstraintSet(s.model, contacts);
    s.n = s.model.nv();
    s.m = s.model.nu();
    s.d = mb::constraintRows(s.model, s.set);
    out.push_back(std::move(s));
  };
  add("box_with_leg", dircon::testing::boxWithLeg(), {"foot", "corner_front"});
  for (const char* robot : {"four_bar", "pendulum_maximal"})
    add(robot, mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + robot + "/model.yaml"), {});
  // A URDF <mimic> coupling row (linear in q) on a double pendulum. (Not the
  // side-by-side coupled pendulums: their H is constant, so the λ row of the
  // Hessian is exactly 0 and the row-relative comparison would measure only
  // differencing noise; nor the Panda pattern, whose 15 g fingers make the
  // differenced reference itself accurate to ~3e-6 only.)
  add("mimic_double_pendulum",
      mb::loadModel(std::string(DIRCON_SOURCE_DIR) + "/tests/multibody/urdf_patterns/mimic_double_pendulum.yaml"), {});
  return out;
}

VectorXd randomKnot(const RobotCase& s, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  VectorXd z(2 * s.n + s.m + s.d);
  for (int i = 0; i < s.n; ++i) z(i) = s.model.q_home(i) + 0.2 * g(rng);
  for (int i = 0; i < s.n; ++i) z(s.n + i) = 0.5 * g(rng);
  for (int i = 0; i < s.m; ++i) z(2 * s.n + i) = g(rng);
  for (int i = 0; i < s.d; ++i) z(2 * s.n + s.m + i) = 5.0 * g(rng);
  return z;
}

VectorXd segment(const RobotCase& s, int slack, bool free_h, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const VectorXd k0 = randomKnot(s, rng), k1 = randomKnot(s, rng);
  VectorXd z(k0.size() + k1.size() + slack + (free_h ? 1 : 0));
  z << k0, k1, VectorXd::Zero(z.size() - k0.size() - k1.size());
  for (int i = 0; i < slack; ++i) z(k0.size() + k1.size() + i) = (i < s.d ? 5.0 : 0.05) * g(rng);
  if (free_h) z(z.size() - 1) = 0.05 + 0.01 * std::abs(g(rng));
  return z;
}

std::vector<RowTarget> allRows(int d) {
  std::vector<RowTarget> t(d);
  for (int i = 0; i < d; ++i) t[i] = {i, -1, 0.01 * i};
  if (d > 1) t[d - 1].free_position = true;
  return t;
}

void printSeed(unsigned seed) {
  std::cout << "seed " << seed << "\n";
  ::testing::Test::RecordProperty("seed", static_cast<int>(seed));
}

}  // namespace

TEST(TermHessians, CollocationDefectsMatchDifferencedJacobians) {
  printSeed(kSeed);
  std::mt19937 rng(kSeed);
  for (const RobotCase& s : robots()) {
    for (DefectKind kind : {DefectKind::kDircon, DefectKind::kHermiteSimpson, DefectKind::kBackwardEuler}) {
      for (bool free_h : {false, true}) {
        const CollocationDefect defect(s.model, s.set, kind, free_h, 0.05);
        checkTerm(defect, segment(s, defect.numSlack(), free_h, rng),
                  rng, s.name + " " + defect.name() + (free_h ? " free h" : " fixed h"));
      }
    }
    if (s.d < 2) continue;
    std::vector<int> slack_rows;  // DIRCON's λ̄, γ̄ on a subset of the rows
    for (int i = 0; i < s.d; i += 2) slack_rows.push_back(i);
    const CollocationDefect reduced(s.model, s.set, DefectKind::kDircon, true, 0.05, nullptr, slack_rows);
    checkTerm(reduced, segment(s, reduced.numSlack(), true, rng), rng, s.name + " dircon_defect on rows 0, 2, ...");
  }
}

TEST(TermHessians, AccelerationTermsMatchDifferencedJacobians) {
  printSeed(kSeed + 1);
  std::mt19937 rng(kSeed + 1);
  for (const RobotCase& s : robots()) {
    for (double a : {0.0, 10.0}) {
      const AccelerationConstraint knot(s.model, s.set, allRows(s.d), a);
      checkTerm(knot, randomKnot(s, rng), rng, s.name + " " + knot.name());
      for (bool free_h : {false, true}) {
        const MidpointAcceleration mid(s.model, s.set, allRows(s.d), a, free_h, 0.05);
        checkTerm(mid, segment(s, s.d, free_h, rng), rng,
                  s.name + " midpoint a=" + std::to_string(a) + (free_h ? " free h" : " fixed h"));
      }
    }
    for (const Quadrature rule : {Quadrature::simpson(), Quadrature::trapezoid()})
      for (bool free_h : {false, true}) {
        const AccelerationCost cost(s.model, s.set, 1e-2, rule, free_h, 0.05);
        checkTerm(cost, segment(s, 0, free_h, rng), rng,
                  s.name + " acceleration cost wc=" + std::to_string(rule.wc) + (free_h ? " free h" : " fixed h"));
      }
  }
}

TEST(TermHessians, KinematicTermsMatchDifferencedJacobians) {
  printSeed(kSeed + 2);
  std::mt19937 rng(kSeed + 2);
  for (const RobotCase& s : robots()) {
    std::vector<RowTarget> targets = {{0, -1, 0.1}};
    if (s.d > 1) targets.push_back({1, 0, 0.0});  // row 1 held at the anchor variable
    const PositionConstraint position(s.model, s.set, targets, 1);
    VectorXd zp(s.n + 1);
    zp << randomKnot(s, rng).head(s.n), 0.3;
    checkTerm(position, zp, rng, s.name + " position");
    std::vector<int> rows;
    for (int i = 0; i < s.d; ++i) rows.push_back(i);
    const VelocityConstraint velocity(s.model, s.set, rows);
    checkTerm(velocity, VectorXd(randomKnot(s, rng).head(2 * s.n)), rng, s.name + " velocity");
  }
}

TEST(TermHessians, CostsAndFrictionConesMatchDifferencedJacobians) {
  printSeed(kSeed + 3);
  std::mt19937 rng(kSeed + 3);
  for (bool explicit_mid : {false, true})
    for (bool free_h : {false, true})
      for (const Quadrature rule : {Quadrature::simpson(), Quadrature::trapezoid()}) {
        const QuadraticSegmentCost cost("effort", Eigen::Vector3d(1.0, 2.0, 0.5), rule, explicit_mid, free_h, 0.05,
                                        0.7);
        VectorXd z = randomWeights(cost.vars(), rng);
        if (free_h) z(z.size() - 1) = 0.07;
        checkTerm(cost, z, rng,
                  std::string("quadratic cost") + (explicit_mid ? " explicit mid" : " hold") +
                      (free_h ? " free h" : " fixed h") + " wc=" + std::to_string(rule.wc));
      }
  for (bool free_h : {false, true}) {  // an explicit midpoint on rows 0 and 2 of y only
    const QuadraticSegmentCost cost("force", Eigen::Vector3d(1.0, 2.0, 0.5), Quadrature::simpson(), true, free_h,
                                    0.05, 0.7, {0, 2});
    ASSERT_EQ(cost.vars(), 3 + 3 + 2 + (free_h ? 1 : 0));
    VectorXd z = randomWeights(cost.vars(), rng);
    if (free_h) z(z.size() - 1) = 0.07;
    checkTerm(cost, z, rng, std::string("quadratic cost, midpoint on rows 0, 2") + (free_h ? " free h" : ""));
  }
  for (int dim : {2, 3})
    for (FrictionModel fm : {FrictionModel::kCone, FrictionModel::kPolyhedral}) {
      const FrictionCone cone(dim, 0.7, fm, 6);
      checkTerm(cone, randomWeights(dim, rng), rng, cone.name() + " " + std::to_string(dim) + "D");
    }
}

namespace {
/// The per-point Hessians against the nested AD, relative to each row's scale
/// (compare): both are exact up to rounding, measured worst 2.2e-8 (biped3d,
/// whose H at the random poses is badly conditioned), below 1e-9 elsewhere.
constexpr double kNestedTolerance = 1e-7;

/// Central differences of the analytic Jacobian are a usable reference on the
/// pendulum and planar_biped only: on biped3d (random poses, light feet) the
/// differenced Hessian itself is off by up to 1e-4 of a row's scale.
/// Where they are, the per-point Hessians must match them to kDifferencedTolerance
/// (the pendulum's DIRCON defect at its draw: 2.3e-6, while it matches the
/// nested AD to 6e-14, i.e. the differences are the limit).
bool differencesAreAccurate(const std::string& robot) { return robot != "biped3d"; }
constexpr double kDifferencedTolerance = 1e-5;

/// The robots of the walking and swing-up problems, with the contact sets of
/// their stance modes: the pendulum (no contact), planar_biped on its left toe
/// and heel, biped3d on the four corners of its left foot.
std::vector<RobotCase> walkingRobots() {
  std::vector<RobotCase> out;
  for (const char* robot : {"pendulum", "planar_biped", "biped3d"}) {
    RobotCase s;
    s.name = robot;
    s.model = mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + robot + "/model.yaml");
    std::vector<std::string> contacts;
    for (const auto& c : s.model.contacts)
      if (c.name.rfind("left", 0) == 0) contacts.push_back(c.name);
    s.set = mb::makeConstraintSet(s.model, contacts);
    s.n = s.model.nv();
    s.m = s.model.nu();
    s.d = mb::constraintRows(s.model, s.set);
    out.push_back(std::move(s));
  }
  return out;
}

/// A term's (per-point) Hessian for random weights against its nested-AD
/// reference AutoDiffTerm<T>::hessian and, where accurate, central differences.
template <class T>
void checkAgainstNested(const T& term, const RobotCase& s, const VectorXd& z, std::mt19937& rng,
                        const std::string& what) {
  const VectorXd w = randomWeights(term.rows(), rng);
  MatrixXd H, ref;
  term.hessian(z, w, H);
  term.AutoDiffTerm<T>::hessian(z, w, ref);
  const Mismatch m = compare(H, ref);
  std::cout << what << ": worst relative error against nested AD " << m.worst << "\n";
  EXPECT_LT(m.worst, kNestedTolerance) << what << ": worst at (" << m.row << ", " << m.col << ")";
  if (differencesAreAccurate(s.name)) {
    EXPECT_LT(compare(H, differencedHessian(term, z, w)).worst, kDifferencedTolerance) << what;
  }
}
}  // namespace

TEST(TermHessians, PerPointDefectHessiansEqualNestedAutodiff) {
  // CollocationDefect::hessian (per-point second derivatives composed through
  // the Hermite–Simpson interpolation, segment_hessians.h) against the nested
  // AD of the whole segment (AutoDiffTerm::hessian) to 1e-8 of each row's
  // scale, and against central differences of the analytic Jacobian: every
  // defect kind, fixed and free h, DIRCON's slack on all and on every other row.
  printSeed(kSeed + 6);
  std::mt19937 rng(kSeed + 6);
  for (const RobotCase& s : walkingRobots()) {
    std::vector<std::vector<int>> slack_choices = {{}};
    if (s.d >= 2) {
      slack_choices.emplace_back();
      for (int i = 0; i < s.d; i += 2) slack_choices.back().push_back(i);
    }
    for (DefectKind kind : {DefectKind::kDircon, DefectKind::kHermiteSimpson, DefectKind::kBackwardEuler})
      for (bool free_h : {false, true})
        for (const auto& rows : slack_choices) {
          if (kind != DefectKind::kDircon && !rows.empty()) continue;
          const CollocationDefect defect(s.model, s.set, kind, free_h, 0.03, nullptr, rows);
          const std::string what = s.name + " " + defect.name() + (free_h ? " free h" : " fixed h") +
                                   (rows.empty() ? "" : " slack on rows 0, 2, ...");
          checkAgainstNested(defect, s, segment(s, defect.numSlack(), free_h, rng), rng, what);
        }
  }
}

TEST(TermHessians, PerPointAccelerationCostHessiansEqualNestedAutodiff) {
  // AccelerationCost::hessian (Gauss–Newton part plus the knots' f̄ second
  // derivatives, segment_hessians.h) against the nested AD of the segment
  // and central differences: Simpson and trapezoid, fixed and free h.
  printSeed(kSeed + 7);
  std::mt19937 rng(kSeed + 7);
  for (const RobotCase& s : walkingRobots())
    for (const Quadrature rule : {Quadrature::simpson(), Quadrature::trapezoid()})
      for (bool free_h : {false, true}) {
        const AccelerationCost cost(s.model, s.set, 1e-2, rule, free_h, 0.03);
        const std::string what = s.name + " acceleration cost wc=" + std::to_string(rule.wc) +
                                 (free_h ? " free h" : " fixed h");
        checkAgainstNested(cost, s, segment(s, 0, free_h, rng), rng, what);
      }
}

TEST(TermHessians, PerPointMidpointVelocityHessiansEqualNestedAutodiff) {
  // MidpointVelocity::hessian (the knots' f̄ second derivatives, h/8 apart)
  // against the nested AD and central differences, on every coordinate and on two.
  printSeed(kSeed + 9);
  std::mt19937 rng(kSeed + 9);
  for (const RobotCase& s : walkingRobots())
    for (bool free_h : {false, true}) {
      std::vector<int> all(s.n), two = {0, s.n - 1};
      for (int i = 0; i < s.n; ++i) all[i] = i;
      for (const auto& coordinates : {all, two}) {
        const MidpointVelocity guard(s.model, s.set, coordinates, free_h, 0.03);
        const std::string what = s.name + " midpoint velocity on " + std::to_string(coordinates.size()) +
                                 " coordinates" + (free_h ? " free h" : " fixed h");
        checkAgainstNested(guard, s, segment(s, 0, free_h, rng), rng, what);
      }
    }
}

TEST(TermHessians, PerPointComparisonSeesEveryBlock) {
  // Every block of the composed defect Hessian matters: the knot blocks
  // (f̄'s second derivatives at each knot), the knot–knot coupling (through
  // the collocation point), the slack rows and the h row; each one zeroed or
  // negated fails the comparison with the nested AD by far.
  printSeed(kSeed + 8);
  std::mt19937 rng(kSeed + 8);
  const RobotCase s = walkingRobots()[1];  // planar_biped
  const CollocationDefect defect(s.model, s.set, DefectKind::kDircon, true, 0.03);
  const VectorXd z = segment(s, defect.numSlack(), true, rng);
  const VectorXd w = randomWeights(defect.rows(), rng);
  MatrixXd H, ref;
  defect.hessian(z, w, H);
  defect.AutoDiffTerm<CollocationDefect>::hessian(z, w, ref);
  ASSERT_LT(compare(H, ref).worst, kNestedTolerance);
  const int K = defect.knotVars(), nz = defect.vars();
  struct Block {
    const char* name;
    int r0, c0, rows, cols;
  };
  for (const Block& b : {Block{"knot 0", 0, 0, K, K}, Block{"knot 1", K, K, K, K}, Block{"knot 0 x knot 1", K, 0, K, K},
                         Block{"slack x knots", 2 * K, 0, defect.numSlack(), 2 * K}, Block{"h row", nz - 1, 0, 1, nz}})
    for (double factor : {0.0, -1.0}) {
      MatrixXd bad = H;
      bad.block(b.r0, b.c0, b.rows, b.cols) *= factor;
      EXPECT_GT(compare(bad, ref).worst, 1e3 * kNestedTolerance) << b.name << " times " << factor;
    }
}

TEST(TermHessians, ComparisonDetectsAWrongHessian) {
  // One entry of the DIRCON defect's block wrong by 1e-4 of its row's scale,
  // or the block of another weight vector, must both be caught.
  printSeed(kSeed + 4);
  std::mt19937 rng(kSeed + 4);
  const RobotCase s = robots()[0];
  const CollocationDefect defect(s.model, s.set, DefectKind::kDircon, true, 0.05);
  const VectorXd z = segment(s, defect.numSlack(), true, rng);
  const VectorXd w = randomWeights(defect.rows(), rng);
  MatrixXd H;
  defect.hessian(z, w, H);
  const MatrixXd ref = differencedHessian(defect, z, w);
  ASSERT_LT(compare(H, ref).worst, kTolerance);
  const int row = s.n + 1, col = static_cast<int>(z.size()) - 1;  // a velocity row, the h column
  MatrixXd bad = H;
  bad(row, col) += 1e-4 * ref.row(row).cwiseAbs().maxCoeff();
  const Mismatch m = compare(bad, ref);
  EXPECT_GT(m.worst, 10 * kTolerance);
  EXPECT_EQ(m.row, row);
  EXPECT_EQ(m.col, col);
  VectorXd w_other = w;
  w_other(0) += 1.0;
  defect.hessian(z, w_other, bad);
  EXPECT_GT(compare(bad, ref).worst, 10 * kTolerance);
}

TEST(TermHessians, AssembledLagrangianHessianMatchesDifferencedGradient) {
  // A whole DIRCON transcription with every cost kind, a free time step and
  // friction: the lower triangle of ∇²L (duplicates summed over bindings)
  // against differences of ∇L = σ∇f + (∂g/∂z)ᵀλ.
  printSeed(kSeed + 5);
  std::mt19937 rng(kSeed + 5);
  const mb::Model model = dircon::testing::boxWithLeg();
  Transcription tr(model, {dircon::testing::boxWithLegMode()}, TranscriptionOptions{});
  tr.addEffortCost(VectorXd::Ones(model.nu()));
  tr.addAccelerationCost(1e-2);
  tr.addForceRegularization(1e-3);
  const Problem& p = tr.problem();
  std::normal_distribution<double> g(0.0, 1.0);
  VectorXd z = p.initialGuess();
  for (int i = 0; i < z.size(); ++i) z(i) += 0.1 * g(rng);
  const VectorXd lambda = randomWeights(p.numConstraints(), rng);
  const double sigma = 0.8;

  const LagrangianHessian lag(p);
  VectorXd values;
  lag.values(z, sigma, lambda, values);
  const int n = p.numVariables();
  MatrixXd H = MatrixXd::Zero(n, n);
  for (int k = 0; k < lag.nonzeros(); ++k) {
    ASSERT_GE(lag.rows()[k], lag.cols()[k]) << "entry " << k << " is not in the lower triangle";
    EXPECT_EQ(H(lag.rows()[k], lag.cols()[k]), 0.0) << "entry (" << lag.rows()[k] << ", " << lag.cols()[k] << ") twice";
    H(lag.rows()[k], lag.cols()[k]) = values(k);
    H(lag.cols()[k], lag.rows()[k]) = values(k);
  }
  std::vector<int> jr, jc;
  p.jacobianStructure(jr, jc);
  auto gradL = [&](const VectorXd& x) {
    VectorXd grad, jv;
    p.costGradient(x, grad);
    p.jacobianValues(x, jv);
    grad *= sigma;
    for (size_t k = 0; k < jr.size(); ++k) grad(jc[k]) += lambda(jr[k]) * jv(k);
    return grad;
  };
  MatrixXd ref(n, n);
  for (int j = 0; j < n; ++j) {
    const double eps = 1e-6 * (1.0 + std::abs(z(j)));
    VectorXd zp = z, zm = z;
    zp(j) += eps;
    zm(j) -= eps;
    ref.col(j) = (gradL(zp) - gradL(zm)) / (2.0 * eps);
  }
  const Mismatch m = compare(H, ref);
  std::cout << "assembled: " << lag.nonzeros() << " nonzeros, worst relative error " << m.worst << "\n";
  EXPECT_LT(m.worst, kTolerance) << "worst at " << p.variableName(m.row) << ", " << p.variableName(m.col);
}

namespace {
/// A term with a Jacobian and no Hessian (Term's default).
class NoHessian : public Term {
 public:
  std::string name() const override { return "no_hessian"; }
  int rows() const override { return 1; }
  int vars() const override { return 1; }
  void evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const override {
    value = VectorXd::Constant(1, z(0) * z(0));
    if (jac) *jac = MatrixXd::Constant(1, 1, 2.0 * z(0));
  }
};
}  // namespace

TEST(TermHessians, BadHessianOptionsAndTermsWithoutHessianAreReported) {
  Problem p;
  p.addVariables("z", 1, VectorXd::Constant(1, -1), VectorXd::Constant(1, 1), VectorXd::Constant(1, 0.5));
  p.addCost(std::make_shared<NoHessian>(), {0}, "no_hessian");
  IpoptOptions o;
  o.hessian_approximation = "newton";
  SolveResult r = solveWithIpopt(p, o);
  EXPECT_EQ(r.status, SolverStatus::kInvalidProblem);
  EXPECT_NE(r.message.find("hessian_approximation"), std::string::npos) << r.message;
  o.hessian_approximation = "limited-memory";
  o.derivative_test = o.derivative_test_second_order = true;
  r = solveWithIpopt(p, o);
  EXPECT_EQ(r.status, SolverStatus::kInvalidProblem);
  EXPECT_NE(r.message.find("derivative_test_second_order"), std::string::npos) << r.message;
  // The exact Hessian on a term that has none: a failed solve naming the term.
  o = IpoptOptions{};
  o.hessian_approximation = "exact";
  r = solveWithIpopt(p, o);
  EXPECT_FALSE(isSuccess(r.status, true));
  EXPECT_NE(r.message.find("no_hessian"), std::string::npos) << r.message;
  o.hessian_approximation = "limited-memory";
  r = solveWithIpopt(p, o);
  EXPECT_TRUE(isSuccess(r.status)) << r.message;
}
