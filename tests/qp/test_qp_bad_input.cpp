// Bad input to the QP solver: every malformed problem is refused up front
// with kInvalidInput and a message naming the argument and the index.
#include <gtest/gtest.h>

#include <limits>

#include "qp/solver.h"

namespace dircon::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A well-formed 3-variable problem with every constraint group.
Problem wellFormed() {
  Problem p;
  p.H = Eigen::Matrix3d::Identity();
  p.g = Eigen::Vector3d(1, 2, 3);
  p.A_eq = Eigen::RowVector3d(1, 1, 1);
  p.b_eq = Eigen::VectorXd::Constant(1, 1.0);
  p.C = Eigen::Matrix<double, 2, 3>::Ones();
  p.c_lo = Eigen::Vector2d(-1, -kInf);
  p.c_hi = Eigen::Vector2d(1, 2);
  p.x_lo = Eigen::Vector3d::Constant(-5);
  p.x_hi = Eigen::Vector3d::Constant(5);
  return p;
}

void expectRefused(const Problem& p, const std::string& needle, const ActiveSet* warm = nullptr) {
  const Result r = solve(p, {}, warm);
  EXPECT_EQ(r.status, Status::kInvalidInput) << r.message;
  EXPECT_NE(r.message.find(needle), std::string::npos) << "message: " << r.message << "\nexpected: " << needle;
  EXPECT_EQ(r.x.size(), 0) << "no solution may be returned";
}

TEST(QpBadInput, WellFormedIsAccepted) {
  EXPECT_EQ(validate(wellFormed()), "");
  EXPECT_EQ(solve(wellFormed()).status, Status::kOptimal);
}

TEST(QpBadInput, Dimensions) {
  Problem p = wellFormed();
  p.H = Eigen::Matrix2d::Identity();
  expectRefused(p, "'H' is 2x2, expected 3x3");
  p = wellFormed();
  p.A_eq = Eigen::RowVector2d(1, 1);
  expectRefused(p, "'A_eq' has 2 columns, expected 3");
  p = wellFormed();
  p.b_eq = Eigen::Vector2d(1, 1);
  expectRefused(p, "'b_eq' has size 2, expected 1");
  p = wellFormed();
  p.C = Eigen::Matrix<double, 2, 4>::Ones();
  expectRefused(p, "'C' has 4 columns, expected 3");
  p = wellFormed();
  p.c_hi = Eigen::Vector3d::Ones();
  expectRefused(p, "'c_hi' has size 3, expected 2");
  p = wellFormed();
  p.x_lo = Eigen::Vector2d::Zero();
  expectRefused(p, "'x_lo' has size 2, expected 3");
  p = wellFormed();
  p.g.resize(0);
  p.H.resize(0, 0);
  expectRefused(p, "no variables");
}

TEST(QpBadInput, NotANumber) {
  Problem p = wellFormed();
  p.g(1) = kNaN;
  expectRefused(p, "'g'(1)");
  p = wellFormed();
  p.H(2, 0) = p.H(0, 2) = kNaN;
  expectRefused(p, "'H'(2,0)");
  p = wellFormed();
  p.C(1, 2) = kInf;
  expectRefused(p, "'C'(1,2)");
  p = wellFormed();
  p.c_lo(0) = kNaN;
  expectRefused(p, "'c_lo'(0)");
  p = wellFormed();
  p.b_eq(0) = kInf;
  expectRefused(p, "'b_eq'(0)");
}

TEST(QpBadInput, InconsistentBounds) {
  Problem p = wellFormed();
  p.c_lo(0) = 2;
  expectRefused(p, "c_lo(0) = 2 > c_hi(0) = 1");
  p = wellFormed();
  p.x_lo(2) = 6;
  expectRefused(p, "x_lo(2) = 6 > x_hi(2) = 5");
  p = wellFormed();
  p.x_lo(1) = kInf;
  p.x_hi(1) = kInf;
  expectRefused(p, "x_lo(1) = +inf");
  p = wellFormed();
  p.c_hi(1) = -kInf;
  p.c_lo(1) = -kInf;
  expectRefused(p, "c_hi(1) = -inf");
}

TEST(QpBadInput, NonSymmetricHessian) {
  Problem p = wellFormed();
  p.H(2, 1) = 0.5;
  expectRefused(p, "H is not symmetric: H(2,1) = 0.5 but H(1,2) = 0");
}

TEST(QpBadInput, WarmStart) {
  const Problem p = wellFormed();
  ActiveSet w;
  w.rows = {Side::kLower};
  w.bounds.assign(3, Side::kInactive);
  expectRefused(p, "warm start 'rows' has size 1, expected 2", &w);
  w.rows = {Side::kInactive, Side::kLower};  // c_lo(1) = -inf
  expectRefused(p, "warm start 'rows'(1) marks an infinite side active", &w);
  w.rows = {Side::kInactive, Side::kInactive};
  w.bounds = {Side::kInactive};
  expectRefused(p, "warm start 'bounds' has size 1, expected 3", &w);
}

}  // namespace
}  // namespace dircon::qp
