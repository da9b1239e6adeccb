// Validation of the dense QP solver against Ipopt (through the project's NLP
// layer) on seeded random QPs: same optimum (x and objective) to 1e-8, same
// verdict on infeasibility. The seed is printed.
//
// Weakly active constraints (active with a zero multiplier: the degenerate
// case) are the exception for x: an interior-point method approaches them
// only like √μ, so Ipopt's x is good to ~1e-6 there while its objective is
// still good to 1e-11. There x is compared with the known optimum x* of the
// generator (to 1e-9) and with Ipopt to 1e-5; the objective to 1e-8.
#include <gtest/gtest.h>

#include <cstdio>

#include "ipopt_oracle.h"
#include "qp/solver.h"
#include "random_qp.h"

namespace dircon::qp {
namespace {

constexpr std::uint64_t kSeed = 20261216;
using nlp::SolverStatus;

struct Case {
  const char* name;
  testing::RandomQpOptions options;
  double x_tol_ipopt = 1e-8;  ///< |x − x_ipopt|∞ / (1 + |x*|∞)
};

void compareWithIpopt(const Case& c, int count) {
  std::printf("%s: seeds %llu..%llu\n", c.name, static_cast<unsigned long long>(kSeed),
              static_cast<unsigned long long>(kSeed + count - 1));
  for (int k = 0; k < count; ++k) {
    const auto qp = testing::randomQp(c.options, kSeed + k);
    const Result ours = solve(qp.problem);
    const auto ipopt = testing::solveWithIpopt(qp.problem);
    SCOPED_TRACE(std::string(c.name) + " seed " + std::to_string(kSeed + k));
    if (c.options.isInfeasible()) {
      EXPECT_EQ(ours.status, Status::kInfeasible) << ours.message;
      EXPECT_EQ(ipopt.status, SolverStatus::kInfeasible) << ipopt.message;
      continue;
    }
    ASSERT_EQ(ours.status, Status::kOptimal) << ours.message;
    ASSERT_TRUE(nlp::isSuccess(ipopt.status)) << ipopt.message;
    const double x_scale = 1 + qp.x_star.cwiseAbs().maxCoeff();
    const double dx = (ours.x - ipopt.z).cwiseAbs().maxCoeff();
    std::printf("  seed %llu: |x - x_ipopt| = %.2e, |f - f_ipopt| = %.2e, |x - x*| = %.2e, %d iterations (Ipopt %d)\n",
                static_cast<unsigned long long>(kSeed + k), dx, std::abs(ours.objective - ipopt.cost),
                (ours.x - qp.x_star).cwiseAbs().maxCoeff(), ours.iterations, ipopt.iterations);
    EXPECT_LE(dx, c.x_tol_ipopt * x_scale);
    EXPECT_NEAR(ours.objective, ipopt.cost, 1e-8 * (1 + std::abs(ipopt.cost)));
    EXPECT_LE((ours.x - qp.x_star).cwiseAbs().maxCoeff(), 1e-9 * x_scale);
  }
}

TEST(QpVsIpopt, ControllerShaped) {
  // Eq. (24)-shaped QPs (planar: 7 velocities, 4 torques, 2 contacts): H is
  // only semidefinite, torque limits and β ≥ 0 are bounds.
  std::printf("controller-shaped: seeds %llu..%llu\n", static_cast<unsigned long long>(kSeed),
              static_cast<unsigned long long>(kSeed + 4));
  int active_bounds = 0;
  for (int k = 0; k < 5; ++k) {
    const auto qp = testing::controllerQp(7, 4, 2, kSeed + k);
    SCOPED_TRACE("controller-shaped seed " + std::to_string(kSeed + k));
    const Result ours = solve(qp.problem);
    const auto ipopt = testing::solveWithIpopt(qp.problem);
    ASSERT_EQ(ours.status, Status::kOptimal) << ours.message;
    ASSERT_TRUE(nlp::isSuccess(ipopt.status)) << ipopt.message;
    const double x_scale = 1 + ours.x.cwiseAbs().maxCoeff();
    const double dx = (ours.x - ipopt.z).cwiseAbs().maxCoeff();
    std::printf("  seed %llu: |x - x_ipopt| = %.2e, |f - f_ipopt| = %.2e, %d active bounds\n",
                static_cast<unsigned long long>(kSeed + k), dx, std::abs(ours.objective - ipopt.cost),
                ours.active_set.size());
    EXPECT_LE(dx, 1e-8 * x_scale);
    EXPECT_NEAR(ours.objective, ipopt.cost, 1e-8 * (1 + std::abs(ipopt.cost)));
    active_bounds += ours.active_set.size();
  }
  EXPECT_GT(active_bounds, 0) << "the cases should exercise the torque limits or β ≥ 0";
}

/// n variables, m_eq equalities, m_in rows, bounds, no weakly active constraint.
testing::RandomQpOptions options(int n, int m_eq, int m_in) {
  testing::RandomQpOptions o;
  o.n = n;
  o.m_eq = m_eq;
  o.m_in = m_in;
  o.p_weak = 0.0;
  return o;
}

TEST(QpVsIpopt, Feasible) { compareWithIpopt({"feasible", options(20, 4, 20)}, 5); }

TEST(QpVsIpopt, RedundantEqualities) {
  auto o = options(20, 5, 15);
  o.m_redundant = 3;
  compareWithIpopt({"redundant equalities", o}, 5);
}

TEST(QpVsIpopt, Degenerate) {
  auto o = options(15, 2, 15);
  o.m_degenerate = 4;
  o.p_weak = 0.3;
  compareWithIpopt({"degenerate", o, 1e-5}, 5);
}

TEST(QpVsIpopt, ManyActiveBounds) {
  auto o = options(30, 3, 5);
  o.p_active = 0.7;
  compareWithIpopt({"active bounds", o}, 5);
}

TEST(QpVsIpopt, SemidefiniteHessian) {
  // rank(H) = 12 of 20 with 3 equalities: H + ρA_eqᵀA_eq is still singular,
  // so this runs the proximal-point path.
  auto o = options(20, 3, 20);
  o.h_rank = 12;
  compareWithIpopt({"semidefinite H", o}, 5);
}

TEST(QpVsIpopt, Infeasible) {
  auto o = options(15, 2, 15);
  o.infeasible = true;
  compareWithIpopt({"infeasible", o}, 5);
}

TEST(QpVsIpopt, InconsistentRedundantEqualities) {
  auto o = options(15, 4, 10);
  o.m_redundant = 2;
  o.inconsistent_equalities = true;
  compareWithIpopt({"inconsistent redundant equalities", o}, 3);
}

}  // namespace
}  // namespace dircon::qp
