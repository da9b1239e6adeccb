// Evaluation errors inside Ipopt's callbacks (issue 23, "Ipopt callbacks"):
// a term that throws, or returns NaN, at a trial point must make that
// callback report "evaluation failed" to Ipopt, which cuts the step back and
// goes on; nothing is thrown past Ipopt, and the reported cost is the cost at
// the point returned, whatever the status.
//
// The problem: minimise f(x) = √(1 + (x − 3)²) (a pseudo-Huber bowl with its
// minimum f = 1 at x = 3) from x = 0, subject to −100 ≤ x ≤ 100 as a
// constraint row. Far from 3 the curvature is small, so both the exact
// Newton step (to x ≈ 30) and the second L-BFGS step (to x ≈ 18) overshoot
// into x > 4, where the trap term fails.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "nlp/ipopt_solver.h"
#include "nlp/problem.h"

using namespace dircon::nlp;

namespace {

enum class Failure { kThrow, kNaN };

/// One variable; the cost √(1 + (x − 3)²) or the constraint row x. For
/// x > trap_above evaluate() throws or gives NaN (counted in `sprung`);
/// hessian() throws everywhere if hessian_throws.
class TrapTerm : public Term {
 public:
  TrapTerm(bool is_cost, Failure failure, double trap_above, bool hessian_throws = false)
      : is_cost_(is_cost), failure_(failure), trap_above_(trap_above), hessian_throws_(hessian_throws) {}
  std::string name() const override { return is_cost_ ? "trap_cost" : "trap_row"; }
  int rows() const override { return 1; }
  int vars() const override { return 1; }
  void evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override {
    const double x = z(0), e = x - 3.0;
    value.resize(1);
    if (jac) jac->resize(1, 1);
    if (x > trap_above_) {
      ++sprung;
      if (failure_ == Failure::kThrow) throw std::runtime_error("trap sprung at x = " + std::to_string(x));
      value(0) = std::numeric_limits<double>::quiet_NaN();
      if (jac) (*jac)(0, 0) = value(0);
      return;
    }
    value(0) = is_cost_ ? std::sqrt(1.0 + e * e) : x;
    if (jac) (*jac)(0, 0) = is_cost_ ? e / std::sqrt(1.0 + e * e) : 1.0;
  }
  void hessian(const Eigen::VectorXd& z, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const override {
    if (hessian_throws_) throw std::logic_error("trap: no Hessian here");
    const double e = z(0) - 3.0;
    H.resize(1, 1);
    H(0, 0) = is_cost_ ? w(0) * std::pow(1.0 + e * e, -1.5) : 0.0;
  }
  mutable std::atomic<int> sprung{0};

 private:
  bool is_cost_;
  Failure failure_;
  double trap_above_;
  bool hessian_throws_;
};

struct TrapProblem {
  Problem problem;
  std::shared_ptr<TrapTerm> cost, row;
};

/// The bowl with the trap in the cost (trap_in_cost) or in the constraint row.
TrapProblem trapProblem(bool trap_in_cost, Failure failure, double trap_above = 4.0, bool hessian_throws = false) {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  TrapProblem t;
  t.problem.addVariables("x", 1, Eigen::VectorXd::Constant(1, -1e3), Eigen::VectorXd::Constant(1, 1e3),
                         Eigen::VectorXd::Zero(1));
  t.cost = std::make_shared<TrapTerm>(true, failure, trap_in_cost ? trap_above : kNever, hessian_throws);
  t.row = std::make_shared<TrapTerm>(false, failure, trap_in_cost ? kNever : trap_above);
  t.problem.addCost(t.cost, {0}, "bowl");
  t.problem.addConstraint(t.row, {0}, Eigen::VectorXd::Constant(1, -100.0), Eigen::VectorXd::Constant(1, 100.0),
                          "row");
  return t;
}

IpoptOptions options(const std::string& hessian) {
  IpoptOptions o;
  o.hessian_approximation = hessian;
  o.tol = 1e-10;
  return o;
}

}  // namespace

TEST(IpoptCallbacks, AFailedEvaluationAtATrialPointCutsTheStep) {
  for (const std::string hessian : {"limited-memory", "exact"}) {
    for (bool in_cost : {false, true}) {
      for (Failure failure : {Failure::kThrow, Failure::kNaN}) {
        SCOPED_TRACE(hessian + (in_cost ? ", trap in the cost" : ", trap in the constraint") +
                     (failure == Failure::kThrow ? ", throws" : ", NaN"));
        TrapProblem t = trapProblem(in_cost, failure);
        const SolveResult r = solveWithIpopt(t.problem, options(hessian));
        const int sprung = t.cost->sprung + t.row->sprung;
        std::cout << hessian << (in_cost ? " cost" : " row") << (failure == Failure::kThrow ? " throw" : " NaN")
                  << ": " << toString(r.status) << ", x = " << r.z(0) << ", cost " << r.cost << ", traps sprung "
                  << sprung << "; " << r.message << "\n";
        EXPECT_GT(sprung, 0) << "the trial steps should reach the trap (x > 4)";
        ASSERT_EQ(r.status, SolverStatus::kSolved) << r.message;
        EXPECT_NEAR(r.z(0), 3.0, 1e-6);
        EXPECT_DOUBLE_EQ(r.cost, t.problem.cost(r.z));
        EXPECT_NEAR(r.cost, 1.0, 1e-10);
        EXPECT_NE(r.message.find("evaluation(s) failed"), std::string::npos) << r.message;
      }
    }
  }
}

TEST(IpoptCallbacks, AFailureAtTheStartingPointIsAFailedSolveWithItsCost) {
  // The constraint row cannot be evaluated anywhere: Ipopt stops at once.
  for (Failure failure : {Failure::kThrow, Failure::kNaN}) {
    TrapProblem t = trapProblem(false, failure, -std::numeric_limits<double>::infinity());
    const SolveResult r = solveWithIpopt(t.problem, options("limited-memory"));
    std::cout << toString(r.status) << ": " << r.message << "\n";
    EXPECT_FALSE(isSuccess(r.status, true)) << r.message;
    ASSERT_EQ(r.z.size(), 1);
    EXPECT_DOUBLE_EQ(r.cost, t.problem.cost(r.z));  // √10 at the start, not 0
    EXPECT_GT(r.cost, 1.0);
    EXPECT_FALSE(std::isfinite(r.max_violation)) << r.max_violation;
    EXPECT_NE(r.message.find("evaluation(s) failed and were reported to Ipopt (first: eval_"), std::string::npos) << r.message;
  }
}

TEST(IpoptCallbacks, AThrowingExactHessianIsAFailedSolve) {
  TrapProblem t = trapProblem(true, Failure::kThrow, std::numeric_limits<double>::infinity(), true);
  const SolveResult r = solveWithIpopt(t.problem, options("exact"));
  std::cout << toString(r.status) << ": " << r.message << "\n";
  EXPECT_FALSE(isSuccess(r.status, true)) << r.message;
  ASSERT_EQ(r.z.size(), 1);
  EXPECT_DOUBLE_EQ(r.cost, t.problem.cost(r.z));
  EXPECT_NE(r.message.find("eval_h: trap: no Hessian here"), std::string::npos) << r.message;
}

TEST(IpoptCallbacks, AnIterationLimitReportsTheCostAtTheReturnedPoint) {
  TrapProblem t = trapProblem(false, Failure::kThrow, std::numeric_limits<double>::infinity());
  IpoptOptions o = options("limited-memory");
  o.max_iter = 2;
  const SolveResult r = solveWithIpopt(t.problem, o);
  EXPECT_EQ(r.status, SolverStatus::kMaxIterations) << r.message;
  ASSERT_EQ(r.z.size(), 1);
  EXPECT_NE(r.z(0), 0.0);  // Ipopt's iterate, not the start
  EXPECT_DOUBLE_EQ(r.cost, t.problem.cost(r.z));
}
