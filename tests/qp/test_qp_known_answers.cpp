// Known-answer tests of the dense QP solver: tiny QPs solved by hand, the
// semidefinite paths, unbounded and non-convex verdicts, KKT conditions and
// warm starts on seeded random QPs (seed printed).
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <random>
#include <set>

#include "qp/solver.h"
#include "random_qp.h"

namespace dircon::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint64_t kSeed = 20261215;

Problem twoVariables(const Eigen::Matrix2d& H, const Eigen::Vector2d& g) {
  Problem p;
  p.H = H;
  p.g = g;
  return p;
}

void setRows(Problem& p, const Eigen::MatrixXd& C, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  p.C = C;
  p.c_lo = lo;
  p.c_hi = hi;
}

void setBounds(Problem& p, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  p.x_lo = lo;
  p.x_hi = hi;
}

void expectOptimal(const Result& r, const Eigen::VectorXd& x, double f, double tol = 1e-12) {
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  EXPECT_LE((r.x - x).cwiseAbs().maxCoeff(), tol) << "x = " << r.x.transpose() << ", expected " << x.transpose();
  EXPECT_NEAR(r.objective, f, tol);
}

/// ‖Hx + g − A_eqᵀy − Cᵀz − w‖∞ and the sign / complementarity conditions.
void expectKkt(const Problem& p, const Result& r, double tol) {
  Eigen::VectorXd res = p.H * r.x + p.g;
  if (p.numEqualities() > 0) res -= p.A_eq.transpose() * r.y;
  if (p.numInequalities() > 0) res -= p.C.transpose() * r.z;
  if (p.hasBounds()) res -= r.w;
  EXPECT_LE(res.cwiseAbs().maxCoeff(), tol * (1 + p.g.cwiseAbs().maxCoeff())) << "stationarity";
  EXPECT_LE(r.max_violation, tol) << "primal feasibility";
  const Eigen::VectorXd cx = p.numInequalities() > 0 ? Eigen::VectorXd(p.C * r.x) : Eigen::VectorXd();
  for (int i = 0; i < p.numInequalities(); ++i) {
    if (r.z(i) > 0) {
      EXPECT_NEAR(cx(i), p.c_lo(i), tol * (1 + std::abs(p.c_lo(i)))) << "row " << i;
    }
    if (r.z(i) < 0) {
      EXPECT_NEAR(cx(i), p.c_hi(i), tol * (1 + std::abs(p.c_hi(i)))) << "row " << i;
    }
  }
  for (int i = 0; i < static_cast<int>(r.w.size()); ++i) {
    if (r.w(i) > 0) {
      EXPECT_NEAR(r.x(i), p.x_lo(i), tol * (1 + std::abs(p.x_lo(i)))) << "bound " << i;
    }
    if (r.w(i) < 0) {
      EXPECT_NEAR(r.x(i), p.x_hi(i), tol * (1 + std::abs(p.x_hi(i)))) << "bound " << i;
    }
  }
}

TEST(QpKnownAnswers, Unconstrained) {
  // min x1² + 2x2² − 2x1 − 4x2: x = (1, 1), f = −3.
  const Result r = solve(twoVariables(Eigen::Vector2d(2, 4).asDiagonal(), Eigen::Vector2d(-2, -4)));
  expectOptimal(r, Eigen::Vector2d(1, 1), -3.0);
  EXPECT_EQ(r.iterations, 0);
}

TEST(QpKnownAnswers, EqualityConstrained) {
  // min ½‖x‖² s.t. x1 + x2 = 2: x = (1, 1), y = 1, f = 1.
  Problem p = twoVariables(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  p.A_eq = Eigen::RowVector2d(1, 1);
  p.b_eq = Eigen::VectorXd::Constant(1, 2.0);
  const Result r = solve(p);
  expectOptimal(r, Eigen::Vector2d(1, 1), 1.0);
  EXPECT_NEAR(r.y(0), 1.0, 1e-12);
}

TEST(QpKnownAnswers, ActiveUpperBounds) {
  // min ½‖x − (2, 2)‖² with x ≤ 1: x = (1, 1), w = Hx + g = (−1, −1).
  Problem p = twoVariables(Eigen::Matrix2d::Identity(), Eigen::Vector2d(-2, -2));
  setBounds(p, Eigen::Vector2d::Constant(-kInf), Eigen::Vector2d::Constant(1.0));
  const Result r = solve(p);
  expectOptimal(r, Eigen::Vector2d(1, 1), -3.0);
  EXPECT_NEAR(r.w(0), -1.0, 1e-12);
  EXPECT_NEAR(r.w(1), -1.0, 1e-12);
  EXPECT_EQ(r.active_set.bounds[0], Side::kUpper);
  EXPECT_EQ(r.active_set.bounds[1], Side::kUpper);
}

TEST(QpKnownAnswers, TwoSidedRowBothSides) {
  // min ½‖x‖² with 2 ≤ x1 + x2 ≤ 3: lower side active, x = (1, 1), z = 1.
  Problem p = twoVariables(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  setRows(p, Eigen::RowVector2d(1, 1), Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 3.0));
  Result r = solve(p);
  expectOptimal(r, Eigen::Vector2d(1, 1), 1.0);
  EXPECT_NEAR(r.z(0), 1.0, 1e-12);
  EXPECT_EQ(r.active_set.rows[0], Side::kLower);
  // −3 ≤ x1 + x2 ≤ −2: upper side, x = (−1, −1), z = −1.
  p.c_lo(0) = -3.0;
  p.c_hi(0) = -2.0;
  r = solve(p);
  expectOptimal(r, Eigen::Vector2d(-1, -1), 1.0);
  EXPECT_NEAR(r.z(0), -1.0, 1e-12);
  EXPECT_EQ(r.active_set.rows[0], Side::kUpper);
  // c_lo = c_hi = 2 is an equality.
  p.c_lo(0) = p.c_hi(0) = 2.0;
  r = solve(p);
  expectOptimal(r, Eigen::Vector2d(1, 1), 1.0);
  EXPECT_EQ(r.active_set.rows[0], Side::kEquality);
}

TEST(QpKnownAnswers, RedundantEqualities) {
  // x1 + x2 = 2 stated three times (scaled): same answer as once.
  Problem p = twoVariables(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  p.A_eq.resize(3, 2);
  p.A_eq << 1, 1, 2, 2, -0.5, -0.5;
  p.b_eq = Eigen::Vector3d(2, 4, -1);
  Result r = solve(p);
  expectOptimal(r, Eigen::Vector2d(1, 1), 1.0);
  expectKkt(p, r, 1e-12);
  // Inconsistent: the second copy asks for x1 + x2 = 2.5.
  p.b_eq(1) = 5.0;
  r = solve(p);
  EXPECT_EQ(r.status, Status::kInfeasible);
  EXPECT_NE(r.message.find("equality row 1 of A_eq"), std::string::npos) << r.message;
}

TEST(QpKnownAnswers, InfeasibleBoxAndEquality) {
  // 0 ≤ x ≤ 1 and x1 + x2 = 3.
  Problem p = twoVariables(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  p.A_eq = Eigen::RowVector2d(1, 1);
  p.b_eq = Eigen::VectorXd::Constant(1, 3.0);
  setBounds(p, Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());
  const Result r = solve(p);
  EXPECT_EQ(r.status, Status::kInfeasible) << r.message;
  EXPECT_FALSE(r.message.empty());
}

TEST(QpKnownAnswers, ZeroRowInconsistent) {
  Problem p = twoVariables(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  setRows(p, Eigen::RowVector2d(0, 0), Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, kInf));
  const Result r = solve(p);
  EXPECT_EQ(r.status, Status::kInfeasible);
  EXPECT_NE(r.message.find("row 0 of C is zero"), std::string::npos) << r.message;
}

TEST(QpKnownAnswers, DegenerateVertex) {
  // min ½‖x + (1, 1)‖² with x ≥ 0, x1 + x2 ≥ 0, x1 − x2 ≥ 0: four constraints
  // active at x = 0 in two dimensions.
  Problem p = twoVariables(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1, 1));
  p.C.resize(2, 2);
  p.C << 1, 1, 1, -1;
  p.c_lo = Eigen::Vector2d::Zero();
  p.c_hi = Eigen::Vector2d::Constant(kInf);
  setBounds(p, Eigen::Vector2d::Zero(), Eigen::Vector2d::Constant(kInf));
  const Result r = solve(p);
  expectOptimal(r, Eigen::Vector2d::Zero(), 0.0);
  expectKkt(p, r, 1e-12);
}

TEST(QpKnownAnswers, LinearProgramByProximalPoint) {
  // H = 0: min −x1 − 2x2 with 0 ≤ x ≤ 1 and x1 + x2 ≤ 1.5: x = (0.5, 1), f = −2.5.
  Problem p = twoVariables(Eigen::Matrix2d::Zero(), Eigen::Vector2d(-1, -2));
  setRows(p, Eigen::RowVector2d(1, 1), Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, 1.5));
  setBounds(p, Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());
  const Result r = solve(p);
  expectOptimal(r, Eigen::Vector2d(0.5, 1.0), -2.5, 1e-10);
  EXPECT_GT(r.prox_iterations, 0);
  expectKkt(p, r, 1e-9);
}

TEST(QpKnownAnswers, SemidefiniteMadeDefiniteByEquality) {
  // min ½x1² − x2 s.t. x1 + x2 = 1: x2 = 1 − x1, f = ½x1² + x1 − 1 → x = (−1, 2), f = −1.5.
  Problem p = twoVariables(Eigen::Vector2d(1, 0).asDiagonal(), Eigen::Vector2d(0, -1));
  p.A_eq = Eigen::RowVector2d(1, 1);
  p.b_eq = Eigen::VectorXd::Constant(1, 1.0);
  const Result r = solve(p);
  expectOptimal(r, Eigen::Vector2d(-1, 2), -1.5, 1e-11);
  EXPECT_EQ(r.prox_iterations, 0);  // H + ρA_eqᵀA_eq is definite
}

TEST(QpKnownAnswers, SemidefiniteNonUniqueMinimiser) {
  // H = 0, min −x1 − x2 with x ≥ 0 and x1 + x2 ≤ 1: f* = −1 on a whole edge.
  Problem p = twoVariables(Eigen::Matrix2d::Zero(), Eigen::Vector2d(-1, -1));
  setRows(p, Eigen::RowVector2d(1, 1), Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, 1.0));
  setBounds(p, Eigen::Vector2d::Zero(), Eigen::Vector2d::Constant(kInf));
  const Result r = solve(p);
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  EXPECT_NEAR(r.objective, -1.0, 1e-10);
  EXPECT_LE(r.max_violation, 1e-10);
}

TEST(QpKnownAnswers, Unbounded) {
  // min ½x1² − x2 with x1 ≥ 0 only: x2 → ∞.
  Problem p = twoVariables(Eigen::Vector2d(1, 0).asDiagonal(), Eigen::Vector2d(0, -1));
  setBounds(p, Eigen::Vector2d(0, -kInf), Eigen::Vector2d::Constant(kInf));
  const Result r = solve(p);
  EXPECT_EQ(r.status, Status::kUnbounded) << r.message;
  // Bounded once x2 ≤ 3: x = (0, 3).
  p.x_hi(1) = 3.0;
  expectOptimal(solve(p), Eigen::Vector2d(0, 3), -3.0, 1e-10);
}

TEST(QpKnownAnswers, NonConvex) {
  const Result r = solve(twoVariables(Eigen::Vector2d(1, -1).asDiagonal(), Eigen::Vector2d::Zero()));
  EXPECT_EQ(r.status, Status::kNonConvex);
  EXPECT_NE(r.message.find("smallest eigenvalue -1"), std::string::npos) << r.message;
}

TEST(QpKnownAnswers, StatusNames) {
  const Status all[] = {Status::kOptimal,     Status::kInfeasible,   Status::kUnbounded,
                        Status::kMaxIterations, Status::kNonConvex,  Status::kInvalidInput,
                        Status::kNumericalError, Status::kNotRun};
  std::set<std::string> names;
  for (Status s : all) names.insert(toString(s));
  EXPECT_EQ(names.size(), std::size(all));
  EXPECT_EQ(toString(Status::kOptimal), "optimal");
  EXPECT_EQ(toString(Status::kInfeasible), "infeasible");
}

TEST(QpRandom, KktAndKnownOptimum) {
  std::printf("QpRandom seed %llu\n", static_cast<unsigned long long>(kSeed));
  for (int k = 0; k < 20; ++k) {
    testing::RandomQpOptions o;
    o.n = 10 + 5 * (k % 5);
    o.m_eq = k % 4;
    o.m_redundant = k % 3;
    o.m_in = o.n;
    o.m_degenerate = k % 2;
    const auto qp = testing::randomQp(o, kSeed + k);
    const Result r = solve(qp.problem);
    ASSERT_EQ(r.status, Status::kOptimal) << "case " << k << ": " << r.message;
    EXPECT_LE((r.x - qp.x_star).cwiseAbs().maxCoeff(), 1e-9 * (1 + qp.x_star.cwiseAbs().maxCoeff())) << "case " << k;
    EXPECT_NEAR(r.objective, qp.f_star, 1e-9 * (1 + std::abs(qp.f_star))) << "case " << k;
    expectKkt(qp.problem, r, 1e-9);
  }
}

TEST(QpRandom, ControllerSizes) {
  // n = 60 and 100 (the controller's range): known optimum, and the infeasible variant.
  std::printf("QpRandom seed %llu\n", static_cast<unsigned long long>(kSeed));
  for (int k = 0; k < 6; ++k) {
    testing::RandomQpOptions o;
    o.n = k < 3 ? 60 : 100;
    o.m_eq = o.n / 3;
    o.m_redundant = 2;
    o.m_in = o.n / 2;
    o.m_degenerate = 2;
    const auto qp = testing::randomQp(o, kSeed + 600 + k);
    const Result r = solve(qp.problem);
    ASSERT_EQ(r.status, Status::kOptimal) << "case " << k << ": " << r.message;
    EXPECT_LE((r.x - qp.x_star).cwiseAbs().maxCoeff(), 1e-9 * (1 + qp.x_star.cwiseAbs().maxCoeff())) << "case " << k;
    expectKkt(qp.problem, r, 1e-9);
    o.infeasible = true;
    const Result bad = solve(testing::randomQp(o, kSeed + 600 + k).problem);
    EXPECT_EQ(bad.status, Status::kInfeasible) << "case " << k << ": " << bad.message;
    EXPECT_EQ(bad.x.size(), 0);
  }
}

TEST(QpRandom, SemidefiniteHessian) {
  std::printf("QpRandom seed %llu\n", static_cast<unsigned long long>(kSeed));
  for (int k = 0; k < 10; ++k) {
    testing::RandomQpOptions o;
    o.n = 20;
    o.h_rank = 12;
    o.m_eq = k % 2 == 0 ? 8 : 3;  // even: H + ρA_eqᵀA_eq definite; odd: proximal iteration
    o.m_in = 20;
    const auto qp = testing::randomQp(o, kSeed + 100 + k);
    const Result r = solve(qp.problem);
    ASSERT_EQ(r.status, Status::kOptimal) << "case " << k << ": " << r.message;
    EXPECT_NEAR(r.objective, qp.f_star, 1e-8 * (1 + std::abs(qp.f_star))) << "case " << k;
    EXPECT_LE((r.x - qp.x_star).cwiseAbs().maxCoeff(), 1e-7 * (1 + qp.x_star.cwiseAbs().maxCoeff())) << "case " << k;
    EXPECT_LE(r.max_violation, 1e-9);
  }
}

TEST(QpRandom, IllConditionedHessianNeverOptimalWithAViolatedConstraint) {
  // Issue 23: with cond(H) = 1e6, 1e9, 1e12 the solver reported kOptimal
  // while its own max_violation was 3.4e-9, 4.6e-6 and 2e-3 (the product
  // J = L⁻ᵀQ loses accuracy as ‖L⁻¹‖ grows). Every optimal result must now
  // meet every constraint to the feasibility tolerance, at the known optimum.
  std::printf("QpRandom seed %llu\n", static_cast<unsigned long long>(kSeed + 900));
  for (double cond : {1e6, 1e9, 1e12, 1e14}) {
    int optimal = 0;
    double worst_violation = 0.0, worst_df = 0.0;
    for (int k = 0; k < 10; ++k) {
      testing::RandomQpOptions o;
      o.n = 10 + 7 * k;  // 10 … 73
      o.m_eq = o.n / 5;
      o.m_in = o.n;
      o.p_weak = 0.0;
      o.h_condition = cond;
      const auto qp = testing::randomQp(o, kSeed + 900 + k);
      const Result r = solve(qp.problem);
      SCOPED_TRACE("cond " + std::to_string(cond) + " n " + std::to_string(o.n));
      if (r.status != Status::kOptimal) {
        std::printf("  cond %.0e n %d: %s: %s\n", cond, o.n, toString(r.status).c_str(), r.message.c_str());
        EXPECT_EQ(r.status, Status::kNumericalError) << r.message;
        EXPECT_NE(r.message.find("residual"), std::string::npos) << r.message;
        continue;
      }
      ++optimal;
      const double scale = 1 + qp.x_star.cwiseAbs().maxCoeff();
      const double df = std::abs(r.objective - qp.f_star) / (1 + std::abs(qp.f_star));
      worst_violation = std::max(worst_violation, r.max_violation / scale);
      worst_df = std::max(worst_df, df);
      EXPECT_LE(r.max_violation, 1e-9 * scale);
      EXPECT_LE(df, 1e-9);
    }
    std::printf("cond %.0e: %d of 10 optimal; worst violation %.2e, worst relative |f - f*| %.2e\n", cond, optimal,
                worst_violation, worst_df);
  }
}

TEST(QpRandom, AResidualTheRefinementCannotRemoveIsANumericalError) {
  // With a feasibility tolerance below round-off no corrective step can meet
  // it: the result is kNumericalError carrying the residual, never kOptimal.
  testing::RandomQpOptions o;
  o.n = 40;
  o.m_eq = 8;
  o.m_in = 40;
  o.p_weak = 0.0;
  o.h_condition = 1e12;
  const auto qp = testing::randomQp(o, kSeed + 950);
  Settings s;
  s.feasibility_tol = 1e-300;
  const Result r = solve(qp.problem, s);
  std::printf("feasibility_tol 1e-300: %s: %s\n", toString(r.status).c_str(), r.message.c_str());
  ASSERT_EQ(r.status, Status::kNumericalError) << r.message;
  EXPECT_NE(r.message.find("residual"), std::string::npos) << r.message;
  EXPECT_GT(r.max_violation, 0.0);
  EXPECT_LT(r.max_violation, 1e-9);  // the corrected point, reported as not optimal
  EXPECT_EQ(r.x.size(), 0);
}

TEST(QpWarmStart, SameAnswerFewerIterations) {
  std::printf("QpWarmStart seed %llu\n", static_cast<unsigned long long>(kSeed));
  testing::RandomQpOptions o;
  o.n = 60;
  o.m_eq = 10;
  o.m_in = 60;
  const auto qp = testing::randomQp(o, kSeed + 200);
  const Result cold = solve(qp.problem);
  ASSERT_EQ(cold.status, Status::kOptimal) << cold.message;
  ASSERT_GT(cold.iterations, 5);
  // The same problem from its own active set: no active-set change left.
  const Result same = solve(qp.problem, {}, &cold.active_set);
  ASSERT_EQ(same.status, Status::kOptimal) << same.message;
  EXPECT_LE((same.x - cold.x).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(same.iterations, 0);
  // A nearby problem (as from one control step to the next): same answer as cold.
  Problem next = qp.problem;
  std::mt19937_64 rng(kSeed + 201);
  std::normal_distribution<double> normal;
  for (int i = 0; i < next.g.size(); ++i) next.g(i) += 1e-3 * normal(rng);
  const Result next_cold = solve(next);
  const Result next_warm = solve(next, {}, &cold.active_set);
  ASSERT_EQ(next_cold.status, Status::kOptimal) << next_cold.message;
  ASSERT_EQ(next_warm.status, Status::kOptimal) << next_warm.message;
  EXPECT_LE((next_warm.x - next_cold.x).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(next_warm.objective, next_cold.objective, 1e-10 * (1 + std::abs(next_cold.objective)));
  EXPECT_LT(next_warm.iterations, next_cold.iterations);
  EXPECT_LT(next_warm.iterations + next_warm.warm_start_changes, next_cold.iterations);
}

TEST(QpWarmStart, WrongGuessStillOptimal) {
  std::printf("QpWarmStart seed %llu\n", static_cast<unsigned long long>(kSeed));
  testing::RandomQpOptions o;
  o.n = 30;
  const auto qp = testing::randomQp(o, kSeed + 300);
  const Result cold = solve(qp.problem);
  ASSERT_EQ(cold.status, Status::kOptimal);
  // Every finite side active (most of them wrong, many dependent).
  ActiveSet guess;
  for (int i = 0; i < qp.problem.numInequalities(); ++i)
    guess.rows.push_back(std::isfinite(qp.problem.c_lo(i)) ? Side::kLower : Side::kUpper);
  for (int i = 0; i < qp.problem.numVariables(); ++i)
    guess.bounds.push_back(std::isfinite(qp.problem.x_hi(i)) ? Side::kUpper
                                                            : std::isfinite(qp.problem.x_lo(i)) ? Side::kLower
                                                                                                : Side::kInactive);
  const Result warm = solve(qp.problem, {}, &guess);
  ASSERT_EQ(warm.status, Status::kOptimal) << warm.message;
  EXPECT_LE((warm.x - cold.x).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(QpWorkspace, ReuseAcrossSizesAndPaths) {
  // One workspace through problems of different sizes and both Hessian paths
  // gives bit-for-bit the answers of fresh workspaces.
  std::printf("QpWorkspace seed %llu\n", static_cast<unsigned long long>(kSeed));
  std::vector<Problem> problems;
  for (int k = 0; k < 4; ++k) {
    testing::RandomQpOptions o;
    o.n = k % 2 == 0 ? 30 : 12;
    o.h_rank = k == 3 ? 6 : -1;
    problems.push_back(testing::randomQp(o, kSeed + 500 + k).problem);
  }
  Workspace ws;
  for (int round = 0; round < 2; ++round)
    for (const Problem& p : problems) {
      const Result fresh = solve(p);
      const Result reused = solve(p, {}, nullptr, ws);
      ASSERT_EQ(fresh.status, Status::kOptimal) << fresh.message;
      ASSERT_EQ(reused.status, Status::kOptimal) << reused.message;
      EXPECT_EQ((fresh.x - reused.x).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ(fresh.iterations, reused.iterations);
    }
}

TEST(QpLimits, MaxIterations) {
  testing::RandomQpOptions o;
  o.n = 30;
  const auto qp = testing::randomQp(o, kSeed + 400);
  Settings s;
  s.max_iterations = 2;
  const Result r = solve(qp.problem, s);
  EXPECT_EQ(r.status, Status::kMaxIterations);
  EXPECT_NE(r.message.find("iteration limit 2"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace dircon::qp
