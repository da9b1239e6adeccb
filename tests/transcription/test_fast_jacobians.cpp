// The chain-rule Jacobians of the dynamics terms (term_jacobians.cpp) against
// the forward-mode AD reference (AutoDiffTerm::evaluateAutodiff) on the
// Atlas-like robots, at seeded random points, for every defect kind, with a
// fixed and a free time step, plain and Baumgarte acceleration constraints,
// the position / velocity constraints, and the knot cache shared by terms.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "common/error.h"
#include "transcription/collocation_defect.h"
#include "transcription/costs.h"
#include "transcription/manifold_constraints.h"
#include "multibody/model.h"

using namespace dircon::transcription;
namespace mb = dircon::multibody;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

constexpr unsigned kSeed = 5150;
constexpr double kTolerance = 1e-9;

/// Worst relative entry error of `fast` against `ref`:
///   max_ij |fast_ij − ref_ij| / s_i,  s_i = max(‖ref_i‖∞, 1e-6 ‖ref‖∞, 1e-300),
/// i.e. relative to the row's largest entry (floored for near-zero rows).
struct Mismatch {
  double worst = 0.0;
  int row = -1, col = -1;
};

Mismatch compareJacobians(const MatrixXd& fast, const MatrixXd& ref) {
  Mismatch m;
  if (fast.rows() != ref.rows() || fast.cols() != ref.cols()) {
    m.worst = std::numeric_limits<double>::infinity();
    return m;
  }
  const double global = ref.size() > 0 ? ref.cwiseAbs().maxCoeff() : 0.0;
  for (int i = 0; i < ref.rows(); ++i) {
    const double s = std::max({ref.row(i).cwiseAbs().maxCoeff(), 1e-6 * global, 1e-300});
    for (int j = 0; j < ref.cols(); ++j) {
      const double e = std::abs(fast(i, j) - ref(i, j)) / s;
      if (e > m.worst) m = {e, i, j};
    }
  }
  return m;
}

struct Robot {
  std::string name;
  std::vector<std::string> contacts;  ///< empty: the model's first four (one 3D foot)
};

std::vector<Robot> robots() {
  return {{"planar_biped", {"left_toe", "left_heel", "right_toe", "right_heel"}},  // rank 6 of d = 8
          {"planar_climber", {"left_toe", "right_heel", "hand"}},
          {"biped3d", {}}};
}

struct RobotCase {
  mb::Model model;
  mb::ConstraintSet set;
  int n = 0, m = 0, d = 0;
};

RobotCase load(const Robot& r) {
  RobotCase s;
  s.model = mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + r.name + "/model.yaml");
  std::vector<std::string> contacts = r.contacts;
  if (contacts.empty())
    for (int i = 0; i < 4; ++i) contacts.push_back(s.model.contacts[i].name);
  s.set = mb::makeConstraintSet(s.model, contacts);
  s.n = s.model.nv();
  s.m = s.model.nu();
  s.d = mb::constraintRows(s.model, s.set);
  return s;
}

/// Random knot variables (q, v, u, λ) near the home pose.
VectorXd randomKnot(const RobotCase& s, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  VectorXd z(2 * s.n + s.m + s.d);
  for (int i = 0; i < s.n; ++i) z(i) = s.model.q_home(i) + 0.1 * g(rng);
  for (int i = 0; i < s.n; ++i) z(s.n + i) = 0.5 * g(rng);
  for (int i = 0; i < s.m; ++i) z(2 * s.n + i) = 5.0 * g(rng);
  for (int i = 0; i < s.d; ++i) z(2 * s.n + s.m + i) = 20.0 * g(rng);
  return z;
}

/// Local variables of a segment: knot0, knot1, `slack` random forces / velocity
/// corrections, and h if free.
VectorXd segment(const RobotCase& s, const VectorXd& k0, const VectorXd& k1, int slack, bool free_h,
                 std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  VectorXd z(k0.size() + k1.size() + slack + (free_h ? 1 : 0));
  z << k0, k1, VectorXd::Zero(z.size() - k0.size() - k1.size());
  for (int i = 0; i < slack; ++i) z(k0.size() + k1.size() + i) = (i < s.d ? 20.0 : 0.05) * g(rng);
  if (free_h) z(z.size() - 1) = 0.04 + 0.01 * std::abs(g(rng));
  return z;
}

/// Fast vs AD Jacobian and values of `term` at z; returns the Jacobian mismatch.
template <class T>
Mismatch fastVsAutodiff(const T& term, const VectorXd& z, const std::string& what) {
  VectorXd v_fast, v_ad;
  MatrixXd J_fast, J_ad;
  term.evaluate(z, v_fast, &J_fast);
  term.evaluateAutodiff(z, v_ad, &J_ad);
  EXPECT_EQ(J_fast.rows(), term.rows()) << what;
  EXPECT_EQ(J_fast.cols(), term.vars()) << what;
  EXPECT_LE((v_fast - v_ad).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + v_ad.cwiseAbs().maxCoeff())) << what;
  const Mismatch mm = compareJacobians(J_fast, J_ad);
  std::cout << what << ": worst relative error " << mm.worst << "\n";
  EXPECT_LT(mm.worst, kTolerance) << what << ": worst at (" << mm.row << ", " << mm.col << ")";
  return mm;
}

std::vector<RowTarget> allRows(int d) {
  std::vector<RowTarget> t(d);
  for (int i = 0; i < d; ++i) t[i] = {i, -1, 0.01 * i};
  if (d > 1) t[d - 1].free_position = true;  // a tangential row: no a² φ term under Baumgarte
  return t;
}

void printSeed(unsigned seed) {
  std::cout << "seed " << seed << "\n";
  ::testing::Test::RecordProperty("seed", static_cast<int>(seed));
}

}  // namespace

TEST(FastJacobians, CollocationDefectsMatchAutodiff) {
  printSeed(kSeed);
  std::mt19937 rng(kSeed);
  for (const Robot& r : robots()) {
    const RobotCase s = load(r);
    for (DefectKind kind : {DefectKind::kDircon, DefectKind::kHermiteSimpson, DefectKind::kBackwardEuler}) {
      for (bool free_h : {false, true}) {
        const CollocationDefect defect(s.model, s.set, kind, free_h, 0.05);
        // A chain of knots: consecutive segments share a knot (cache hits),
        // then the first segment again (cache misses).
        std::vector<VectorXd> knots;
        for (int k = 0; k < 4; ++k) knots.push_back(randomKnot(s, rng));
        std::vector<int> order = {0, 1, 2, 0};
        for (int k : order) {
          const VectorXd z = segment(s, knots[k], knots[k + 1], defect.numSlack(), free_h, rng);
          fastVsAutodiff(defect, z, r.name + " " + defect.name() + (free_h ? " free h" : " fixed h") +
                                        " segment " + std::to_string(k));
        }
      }
    }
    // DIRCON's λ̄, γ̄ on a subset of the rows (the independent ones in a transcription).
    std::vector<int> slack_rows;
    for (int i = 0; i < s.d; i += 2) slack_rows.push_back(i);
    if (s.d < 2) continue;
    for (bool free_h : {false, true}) {
      const CollocationDefect defect(s.model, s.set, DefectKind::kDircon, free_h, 0.05, nullptr, slack_rows);
      ASSERT_EQ(defect.numSlack(), 2 * static_cast<int>(slack_rows.size()));
      const VectorXd z = segment(s, randomKnot(s, rng), randomKnot(s, rng), defect.numSlack(), free_h, rng);
      fastVsAutodiff(defect, z, r.name + " dircon_defect on rows 0, 2, ..." + (free_h ? " free h" : " fixed h"));
    }
  }
}

TEST(FastJacobians, ReducedSlackEqualsTheFullDefectWithZerosOnTheOtherRows) {
  // λ̄ = E_S λ̄_S, γ̄ = E_S γ̄_S: the same value as the full defect with the
  // dropped rows at 0, and its Jacobian's columns of the selected rows.
  std::mt19937 rng(kSeed + 7);
  for (const Robot& r : robots()) {
    const RobotCase s = load(r);
    if (s.d < 2) continue;
    const std::vector<int> rows = {0, s.d - 1};
    const CollocationDefect full(s.model, s.set, DefectKind::kDircon, true, 0.05);
    const CollocationDefect reduced(s.model, s.set, DefectKind::kDircon, true, 0.05, nullptr, rows);
    const VectorXd k0 = randomKnot(s, rng), k1 = randomKnot(s, rng);
    const VectorXd zr = segment(s, k0, k1, reduced.numSlack(), true, rng);
    const int K = static_cast<int>(k0.size());
    VectorXd zf = VectorXd::Zero(full.vars());
    zf.head(2 * K) = zr.head(2 * K);
    for (int i = 0; i < 2; ++i) {
      zf(2 * K + rows[i]) = zr(2 * K + i);
      zf(2 * K + s.d + rows[i]) = zr(2 * K + 2 + i);
    }
    zf(zf.size() - 1) = zr(zr.size() - 1);
    VectorXd vf, vr;
    MatrixXd Jf, Jr;
    full.evaluate(zf, vf, &Jf);
    reduced.evaluate(zr, vr, &Jr);
    EXPECT_LE((vf - vr).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + vf.cwiseAbs().maxCoeff())) << r.name;
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE((Jf.col(2 * K + rows[i]) - Jr.col(2 * K + i)).cwiseAbs().maxCoeff(), 1e-12) << r.name;
      EXPECT_LE((Jf.col(2 * K + s.d + rows[i]) - Jr.col(2 * K + 2 + i)).cwiseAbs().maxCoeff(), 1e-12) << r.name;
    }
  }
  const RobotCase s = load(robots().front());
  EXPECT_THROW(CollocationDefect(s.model, s.set, DefectKind::kHermiteSimpson, true, 0.05, nullptr, {0}),
               dircon::ArgumentError);
  EXPECT_THROW(CollocationDefect(s.model, s.set, DefectKind::kDircon, true, 0.05, nullptr, {s.d}),
               dircon::ArgumentError);
}

TEST(FastJacobians, AccelerationTermsMatchAutodiff) {
  printSeed(kSeed + 1);
  std::mt19937 rng(kSeed + 1);
  for (const Robot& r : robots()) {
    const RobotCase s = load(r);
    for (double a : {0.0, 10.0}) {  // plain (eq. 5) and Baumgarte
      const AccelerationConstraint knot(s.model, s.set, allRows(s.d), a);
      fastVsAutodiff(knot, randomKnot(s, rng), r.name + " " + knot.name());
      for (bool free_h : {false, true}) {
        const MidpointAcceleration mid(s.model, s.set, allRows(s.d), a, free_h, 0.05);
        const VectorXd z = segment(s, randomKnot(s, rng), randomKnot(s, rng), s.d, free_h, rng);
        fastVsAutodiff(mid, z, r.name + " midpoint a=" + std::to_string(a) + (free_h ? " free h" : " fixed h"));
      }
    }
    for (const Quadrature rule : {Quadrature::simpson(), Quadrature::trapezoid()})
      for (bool free_h : {false, true}) {
        const AccelerationCost cost(s.model, s.set, 1e-3, rule, free_h, 0.05);
        const VectorXd z = segment(s, randomKnot(s, rng), randomKnot(s, rng), 0, free_h, rng);
        fastVsAutodiff(cost, z, r.name + " acceleration cost wc=" + std::to_string(rule.wc) +
                                    (free_h ? " free h" : " fixed h"));
      }
  }
}

TEST(FastJacobians, ComparisonDetectsACorruptedJacobian) {
  printSeed(kSeed + 2);
  std::mt19937 rng(kSeed + 2);
  const RobotCase s = load(robots()[0]);
  const CollocationDefect defect(s.model, s.set, DefectKind::kDircon, true, 0.05);
  const VectorXd z = segment(s, randomKnot(s, rng), randomKnot(s, rng), defect.numSlack(), true, rng);
  VectorXd v;
  MatrixXd J_fast, J_ad;
  defect.evaluate(z, v, &J_fast);
  defect.evaluateAutodiff(z, v, &J_ad);
  ASSERT_LT(compareJacobians(J_fast, J_ad).worst, kTolerance);
  // One wrong entry in the q columns, then one in the free-h column, each
  // 1e-7 of its row's scale: both must be caught at the 1e-9 tolerance.
  for (int col : {2, static_cast<int>(z.size()) - 1}) {
    MatrixXd bad = J_fast;
    const int row = s.n + 1;
    bad(row, col) += 1e-7 * J_ad.row(row).cwiseAbs().maxCoeff();
    const Mismatch m = compareJacobians(bad, J_ad);
    EXPECT_GT(m.worst, 10 * kTolerance) << "column " << col;
    EXPECT_EQ(m.row, row);
    EXPECT_EQ(m.col, col);
  }
  // A transposed shape is a mismatch too.
  EXPECT_TRUE(std::isinf(compareJacobians(J_fast.transpose(), J_ad).worst));
}

TEST(FastJacobians, KinematicTermsAndSharedKnotCacheMatchAutodiff) {
  printSeed(kSeed + 3);
  std::mt19937 rng(kSeed + 3);
  for (const Robot& r : robots()) {
    const RobotCase s = load(r);
    // Position: rows 0 and 1 held at fixed values, row 2 at anchor variable 1.
    std::vector<RowTarget> targets = {{0, -1, 0.1}, {1, -1, -0.2}, {2, 1, 0.0}};
    const PositionConstraint position(s.model, s.set, targets, 2);
    VectorXd zp(s.n + 2);
    zp << randomKnot(s, rng).head(s.n), 0.3, -0.4;
    fastVsAutodiff(position, zp, r.name + " position");
    // Velocity and the acceleration terms sharing one cache: the acceleration
    // constraint fills it, the velocity constraint reads the knot's entry,
    // the cost hits it; then a knot the cache has not seen (AD fallback).
    auto cache = std::make_shared<KnotDynamicsCache>(4);
    std::vector<int> rows;
    for (int i = 0; i < s.d; ++i) rows.push_back(i);
    const VelocityConstraint velocity(s.model, s.set, rows, cache);
    const AccelerationConstraint accel(s.model, s.set, allRows(s.d), 5.0, cache);
    const AccelerationCost cost(s.model, s.set, 1e-3, Quadrature::simpson(), false, 0.05, cache);
    VectorXd previous = randomKnot(s, rng);
    for (int k = 0; k < 3; ++k) {
      const VectorXd knot = randomKnot(s, rng);
      const std::string tag = r.name + " knot " + std::to_string(k);
      if (k < 2) fastVsAutodiff(accel, knot, tag + " baumgarte (cache fill)");
      fastVsAutodiff(velocity, VectorXd(knot.head(2 * s.n)), tag + " velocity");
      VectorXd zs(cost.vars());
      zs << previous, knot;
      fastVsAutodiff(cost, zs, tag + " cost");
      previous = knot;
    }
  }
}
