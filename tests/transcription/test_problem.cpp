// NLP assembly, bad input, and honest failure reporting.
#include <gtest/gtest.h>

#include "common/error.h"
#include "transcription/costs.h"
#include "nlp/ipopt_solver.h"
#include "transcription/transcription.h"
#include "test_systems.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
using dircon::ArgumentError;

namespace {

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ArgumentError& e) {
    return e.what();
  }
  return "<no error>";
}

}  // namespace

TEST(Problem, RejectsInconsistentBoundsAndNaN) {
  Problem p;
  EXPECT_NE(errorOf([&] {
              p.addVariables("a", 2, Eigen::Vector2d(0, 2), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1));
            }).find("lower bound 2 above upper bound 1"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              p.addVariables("b", 1, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1),
                             Eigen::VectorXd::Constant(1, std::nan("")));
            }).find("'b'"),
            std::string::npos);
  p.addVariables("c", 2);
  EXPECT_NE(errorOf([&] { p.setBounds(1, 3.0, 2.0); }).find("c[1]"), std::string::npos);
  EXPECT_NE(errorOf([&] {
              p.addEquality(std::make_shared<LinearTerm>(Eigen::MatrixXd::Ones(1, 3), "lin"), {0, 1}, "lin[0]");
            }).find("lin[0]"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              p.addEquality(std::make_shared<LinearTerm>(Eigen::MatrixXd::Ones(1, 2), "lin"), {0, 0}, "dup");
            }).find("twice"),
            std::string::npos);
}

TEST(Transcription, RejectsBadModes) {
  const auto model = dircon::testing::slider(0.0, true);
  ModeSpec m;
  m.num_knots = 1;
  EXPECT_NE(errorOf([&] { Transcription(model, {m}, {}); }).find("num_knots must be >= 2"), std::string::npos);
  m.num_knots = 5;
  m.contacts = {"nowhere"};
  EXPECT_NE(errorOf([&] { Transcription(model, {m}, {}); }).find("unknown contact 'nowhere'"), std::string::npos);
  m.contacts = {};
  Transcription tr(model, {m}, {});
  EXPECT_NE(errorOf([&] { tr.fixState(0, 0, Eigen::VectorXd::Zero(3)); }).find("'x' has size 3, expected 2"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { tr.fixState(0, 0, Eigen::Vector2d(0, std::nan(""))); }).find("non-finite"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { parseMethod("rk4"); }).find("'rk4'"), std::string::npos);
}

TEST(Transcription, InfeasibleProblemIsReportedAsFailure) {
  // q̈ = u with |u| <= 1 cannot travel 10 m from rest to rest in 1 s.
  const auto model = dircon::testing::slider(0.0, true);
  ModeSpec m;
  m.num_knots = 6;
  m.h = 0.2;
  Transcription tr(model, {m}, {});
  tr.fixState(0, 0, Eigen::Vector2d(0, 0));
  tr.fixState(0, 5, Eigen::Vector2d(10, 0));
  IpoptOptions o;
  o.max_iter = 200;
  const SolveResult r = solveWithIpopt(tr.problem(), o);
  EXPECT_FALSE(isSuccess(r.status, true)) << r.message;
  EXPECT_GT(r.max_violation, 1e-3);
  EXPECT_NE(r.message.find("Ipopt returned"), std::string::npos);
}

TEST(Transcription, IterationLimitIsNotSuccess) {
  const auto model = dircon::testing::slider(0.0, true);
  ModeSpec m;
  m.num_knots = 11;
  m.h = 0.2;
  Transcription tr(model, {m}, {});
  tr.fixState(0, 0, Eigen::Vector2d(0, 0));
  tr.fixState(0, 10, Eigen::Vector2d(1, 0));
  tr.addEffortCost(Eigen::VectorXd::Ones(1));
  IpoptOptions o;
  o.max_iter = 1;
  const SolveResult r = solveWithIpopt(tr.problem(), o);
  EXPECT_EQ(r.status, SolverStatus::kMaxIterations) << r.message;
  EXPECT_FALSE(isSuccess(r.status, true));
}
