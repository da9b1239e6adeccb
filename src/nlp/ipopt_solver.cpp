#include "nlp/ipopt_solver.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include <unistd.h>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpIpoptData.hpp>
#include <coin/IpTNLP.hpp>

#include "common/cpu_time.h"
#include "nlp/hessian.h"

namespace dircon::nlp {
namespace {

using Clock = std::chrono::steady_clock;

/// One callback's wall and CPU time, added to the totals when it ends.
struct CallbackTimer {
  CallbackTimer(double& wall, double& cpu) : wall_(wall), cpu_(cpu) {}
  ~CallbackTimer() {
    wall_ += std::chrono::duration<double>(Clock::now() - t0_).count();
    cpu_ += threadCpuSeconds() - c0_;
  }
  double& wall_;
  double& cpu_;
  Clock::time_point t0_ = Clock::now();
  double c0_ = threadCpuSeconds();
};

class ProblemTNLP : public Ipopt::TNLP {
 public:
  ProblemTNLP(const Problem& p, bool exact_hessian, Eigen::VectorXd variable_scaling = {})
      : p_(p), hess_(exact_hessian ? std::make_unique<LagrangianHessian>(p) : nullptr),
        x_scaling_(std::move(variable_scaling)) {}

  /// Only called with nlp_scaling_method "user-scaling" (variable_scaling given).
  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n,
                              Ipopt::Number* x_scaling, bool& use_g_scaling, Ipopt::Index m,
                              Ipopt::Number* g_scaling) override {
    return guarded("get_scaling_parameters", [&] {
      constexpr double kMaxGradient = 100.0;  // Ipopt's nlp_scaling_max_gradient
      const Eigen::VectorXd& z = p_.initialGuess();
      use_x_scaling = true;
      Eigen::Map<Eigen::VectorXd>(x_scaling, n) = x_scaling_;
      // Gradients with respect to z̃ = s z are ∂/∂z divided by s.
      p_.costGradient(z, buf_);
      const double g_obj = buf_.cwiseQuotient(x_scaling_).cwiseAbs().maxCoeff();
      obj_scaling = g_obj > kMaxGradient ? kMaxGradient / g_obj : 1.0;
      std::vector<int> rows, cols;
      p_.jacobianStructure(rows, cols);
      p_.jacobianValues(z, buf_);
      Eigen::VectorXd row_max = Eigen::VectorXd::Zero(m);
      for (size_t e = 0; e < rows.size(); ++e)
        row_max(rows[e]) = std::max(row_max(rows[e]), std::abs(buf_(e) / x_scaling_(cols[e])));
      use_g_scaling = true;
      for (int i = 0; i < m; ++i) g_scaling[i] = row_max(i) > kMaxGradient ? kMaxGradient / row_max(i) : 1.0;
      return std::isfinite(obj_scaling) && row_max.allFinite();
    });
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    return guarded("get_nlp_info", [&] {
      n = p_.numVariables();
      m = p_.numConstraints();
      nnz_jac_g = p_.jacobianNonzeros();
      nnz_h_lag = hess_ ? hess_->nonzeros() : 0;
      index_style = C_STYLE;
      return true;
    });
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    return guarded("get_bounds_info", [&] {
      const double big = 1e19;  // Ipopt's infinity
      auto clip = [&](double v) { return std::max(-big, std::min(big, v)); };
      for (int i = 0; i < n; ++i) {
        x_l[i] = clip(p_.variableLower()(i));
        x_u[i] = clip(p_.variableUpper()(i));
      }
      const Eigen::VectorXd gl = p_.constraintLower(), gu = p_.constraintUpper();
      for (int i = 0; i < m; ++i) {
        g_l[i] = clip(gl(i));
        g_u[i] = clip(gu(i));
      }
      return true;
    });
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (init_z || init_lambda) return false;
    for (int i = 0; i < n; ++i) x[i] = p_.initialGuess()(i);
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& obj) override {
    return guarded("eval_f", [&] {
      obj = p_.cost(Eigen::Map<const Eigen::VectorXd>(x, n));
      return std::isfinite(obj);
    });
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    return guarded("eval_grad_f", [&] {
      p_.costGradient(Eigen::Map<const Eigen::VectorXd>(x, n), buf_);
      Eigen::Map<Eigen::VectorXd>(grad, n) = buf_;
      return buf_.allFinite();
    });
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    return guarded("eval_g", [&] {
      p_.constraints(Eigen::Map<const Eigen::VectorXd>(x, n), buf_);
      Eigen::Map<Eigen::VectorXd>(g, m) = buf_;
      return buf_.allFinite();
    });
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    return guarded("eval_jac_g", [&] {
      if (!values) {
        std::vector<int> r, c;
        p_.jacobianStructure(r, c);
        std::copy(r.begin(), r.end(), iRow);
        std::copy(c.begin(), c.end(), jCol);
        return true;
      }
      p_.jacobianValues(Eigen::Map<const Eigen::VectorXd>(x, n), buf_);
      Eigen::Map<Eigen::VectorXd>(values, nele) = buf_;
      return buf_.allFinite();
    });
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool, Ipopt::Index nele, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    if (!hess_) return false;
    return guarded("eval_h", [&] {
      if (!values) {
        std::copy(hess_->rows().begin(), hess_->rows().end(), iRow);
        std::copy(hess_->cols().begin(), hess_->cols().end(), jCol);
        return true;
      }
      hess_->values(Eigen::Map<const Eigen::VectorXd>(x, n), obj_factor,
                    Eigen::Map<const Eigen::VectorXd>(lambda, m), buf_);
      Eigen::Map<Eigen::VectorXd>(values, nele) = buf_;
      return buf_.allFinite();
    });
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number, const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities*) override {
    try {
      z_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    } catch (...) {  // out of memory: no point is reported
      z_.resize(0);
    }
    if (ip_data) iterations_ = ip_data->iter_count();
  }

  double callbackSeconds() const { return callback_seconds_; }
  /// Evaluations that failed (an exception or a non-finite value), each
  /// reported to Ipopt as "evaluation failed"; the first one's description.
  int evaluationFailures() const { return evaluation_failures_; }
  const std::string& firstFailure() const { return first_failure_; }
  double callbackCpuSeconds() const { return callback_cpu_seconds_; }
  const Eigen::VectorXd& z() const { return z_; }
  int iterations() const { return iterations_; }

 private:
  CallbackTimer time() { return CallbackTimer(callback_seconds_, callback_cpu_seconds_); }
  /// Runs one callback body (true: evaluated, all values finite). An
  /// exception or a non-finite value becomes Ipopt's "evaluation failed"
  /// (false): Ipopt cuts the step back (or stops with a failure status at
  /// the starting point); nothing is thrown past Ipopt.
  template <class F>
  bool guarded(const char* callback, F&& body) {
    const CallbackTimer timer = time();
    try {
      if (body()) return true;
      noteFailure(callback, "a non-finite value");
    } catch (const std::exception& e) {
      noteFailure(callback, e.what());
    } catch (...) {
      noteFailure(callback, "an exception of unknown type");
    }
    return false;
  }
  void noteFailure(const char* callback, const char* what) noexcept {
    if (evaluation_failures_++ > 0) return;
    try {
      first_failure_ = std::string(callback) + ": " + what;
    } catch (...) {  // out of memory: the count still says it
    }
  }
  const Problem& p_;
  std::unique_ptr<LagrangianHessian> hess_;  ///< only with hessian_approximation "exact"
  Eigen::VectorXd x_scaling_;                ///< IpoptOptions::variable_scaling
  int evaluation_failures_ = 0;
  std::string first_failure_;
  Eigen::VectorXd buf_;
  Eigen::VectorXd z_;
  int iterations_ = 0;
  double callback_seconds_ = 0.0;
  double callback_cpu_seconds_ = 0.0;
};

SolverStatus mapStatus(Ipopt::ApplicationReturnStatus s) {
  using A = Ipopt::ApplicationReturnStatus;
  switch (s) {
    case A::Solve_Succeeded: return SolverStatus::kSolved;
    case A::Solved_To_Acceptable_Level: return SolverStatus::kSolvedToAcceptableLevel;
    case A::Infeasible_Problem_Detected: return SolverStatus::kInfeasible;
    case A::Search_Direction_Becomes_Too_Small: return SolverStatus::kSearchDirectionTooSmall;
    case A::Diverging_Iterates: return SolverStatus::kDiverging;
    case A::User_Requested_Stop: return SolverStatus::kUserStop;
    case A::Feasible_Point_Found: return SolverStatus::kFeasiblePointFound;  // not optimal: never acceptable
    case A::Maximum_Iterations_Exceeded: return SolverStatus::kMaxIterations;
    case A::Restoration_Failed: return SolverStatus::kRestorationFailed;
    case A::Error_In_Step_Computation: return SolverStatus::kErrorInStepComputation;
    case A::Maximum_CpuTime_Exceeded: return SolverStatus::kMaxTime;
    case A::Not_Enough_Degrees_Of_Freedom: return SolverStatus::kNotEnoughDegreesOfFreedom;
    case A::Invalid_Problem_Definition:
    case A::Invalid_Option:
    case A::Invalid_Number_Detected: return SolverStatus::kInvalidProblem;
    default: return SolverStatus::kInternalError;
  }
}

std::string ipoptName(Ipopt::ApplicationReturnStatus s) {
  using A = Ipopt::ApplicationReturnStatus;
  switch (s) {
    case A::Solve_Succeeded: return "Solve_Succeeded";
    case A::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case A::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case A::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case A::Diverging_Iterates: return "Diverging_Iterates";
    case A::User_Requested_Stop: return "User_Requested_Stop";
    case A::Feasible_Point_Found: return "Feasible_Point_Found";
    case A::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case A::Restoration_Failed: return "Restoration_Failed";
    case A::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case A::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case A::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case A::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case A::Invalid_Option: return "Invalid_Option";
    case A::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case A::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case A::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case A::Insufficient_Memory: return "Insufficient_Memory";
    default: return "Internal_Error";
  }
}

/// Reads Ipopt's derivative-checker report out of its output file.
void parseDerivativeTest(const std::string& file, SolveResult& r) {
  std::ifstream in(file);
  std::string line;
  std::ostringstream report;
  r.derivative_errors = -1;
  const std::regex detected("Derivative checker detected ([0-9]+) error");
  std::smatch m;
  while (std::getline(in, line)) {
    if (line.find("No errors detected by derivative checker") != std::string::npos) r.derivative_errors = 0;
    if (std::regex_search(line, m, detected)) r.derivative_errors = std::stoi(m[1]);
    if (line.find("* grad_f[") != std::string::npos || line.find("* jac_g ") != std::string::npos ||
        line.find("jac_g [") != std::string::npos || line.find("obj_hess[") != std::string::npos ||
        line.find("constr_hess[") != std::string::npos)
      report << line << "\n";
  }
  r.derivative_report = report.str();
}

/// The point Ipopt returned (its starting point if it returned none) with
/// its cost and violation evaluated here, so that the numbers describe the
/// point itself whatever the status. A point where the problem cannot be
/// evaluated gets cost and violation NaN and is never a success.
void reportReturnedPoint(const Problem& problem, const Eigen::VectorXd& returned, SolveResult& r,
                         std::ostringstream& msg) {
  r.z = returned.size() == problem.numVariables() ? returned : problem.initialGuess();
  if (returned.size() != problem.numVariables()) msg << " without a point (the starting point is reported)";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto evaluated = [&](const char* what, auto&& f) {
    try {
      return f();
    } catch (const std::exception& e) {
      msg << "; the " << what << " cannot be evaluated at the returned point: " << e.what();
      return nan;
    }
  };
  r.cost = evaluated("cost", [&] { return problem.cost(r.z); });
  r.max_violation = evaluated("constraints", [&] { return problem.maxViolation(r.z, &r.worst_constraint); });
  if (!std::isfinite(r.cost) || !std::isfinite(r.max_violation)) {
    if (isSuccess(r.status, true)) r.status = SolverStatus::kInternalError;
    msg << "; cost " << r.cost << " at the returned point";
  }
  msg << "; max violation " << r.max_violation << (r.worst_constraint.empty() ? "" : " at " + r.worst_constraint);
}

}  // namespace

std::string toString(SolverStatus s) {
  switch (s) {
    case SolverStatus::kSolved: return "solved";
    case SolverStatus::kSolvedToAcceptableLevel: return "solved_to_acceptable_level";
    case SolverStatus::kInfeasible: return "infeasible";
    case SolverStatus::kMaxIterations: return "max_iterations";
    case SolverStatus::kMaxTime: return "max_time";
    case SolverStatus::kSearchDirectionTooSmall: return "search_direction_too_small";
    case SolverStatus::kDiverging: return "diverging";
    case SolverStatus::kRestorationFailed: return "restoration_failed";
    case SolverStatus::kErrorInStepComputation: return "error_in_step_computation";
    case SolverStatus::kNotEnoughDegreesOfFreedom: return "not_enough_degrees_of_freedom";
    case SolverStatus::kInvalidProblem: return "invalid_problem";
    case SolverStatus::kUserStop: return "user_stop";
    case SolverStatus::kInternalError: return "internal_error";
    case SolverStatus::kNotRun: return "not_run";
    case SolverStatus::kFeasiblePointFound: return "feasible_point_found";
    case SolverStatus::kConstraintViolated: return "solved_but_constraint_violated";
    case SolverStatus::kOffManifoldBetweenKnots: return "solved_but_off_manifold_between_knots";
    case SolverStatus::kNotPeriodic: return "solved_but_not_periodic";
  }
  return "unknown";
}

bool isSuccess(SolverStatus s, bool accept_acceptable) {
  return s == SolverStatus::kSolved || (accept_acceptable && s == SolverStatus::kSolvedToAcceptableLevel);
}

SolveResult solveWithIpopt(const Problem& problem, const IpoptOptions& o) {
  // Unique per process and call: parallel test processes and threads never share a log.
  static std::atomic<long> log_counter{0};
  SolveResult r;
  if (o.hessian_approximation != "exact" && o.hessian_approximation != "limited-memory") {
    r.status = SolverStatus::kInvalidProblem;
    r.message = "IpoptOptions::hessian_approximation must be 'exact' or 'limited-memory'; got '" +
                o.hessian_approximation + "'";
    return r;
  }
  if (o.derivative_test && o.derivative_test_second_order && o.hessian_approximation != "exact") {
    r.status = SolverStatus::kInvalidProblem;
    r.message = "IpoptOptions::derivative_test_second_order needs hessian_approximation 'exact'";
    return r;
  }
  if (o.variable_scaling.size() &&
      (o.variable_scaling.size() != problem.numVariables() || !o.variable_scaling.allFinite() ||
       !(o.variable_scaling.array() > 0.0).all())) {
    r.status = SolverStatus::kInvalidProblem;
    r.message = "IpoptOptions::variable_scaling must have one positive finite entry per variable (" +
                std::to_string(problem.numVariables()) + "); got " + std::to_string(o.variable_scaling.size()) +
                " entries";
    return r;
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", o.tol);
  app->Options()->SetNumericValue("constr_viol_tol", o.constr_viol_tol);
  app->Options()->SetNumericValue("acceptable_tol", o.acceptable_tol);
  app->Options()->SetIntegerValue("max_iter", o.max_iter);
  app->Options()->SetNumericValue("max_cpu_time", o.max_cpu_time);
  app->Options()->SetIntegerValue("print_level", o.print_level);
  app->Options()->SetStringValue("hessian_approximation", o.hessian_approximation);
  app->Options()->SetIntegerValue("limited_memory_max_history", o.limited_memory_max_history);
  app->Options()->SetStringValue("linear_solver", o.linear_solver);
  if (o.linear_solver == "mumps") {
    app->Options()->SetIntegerValue("mumps_mem_percent", o.mumps_mem_percent);
    app->Options()->SetIntegerValue("mumps_pivot_order", o.mumps_pivot_order);
    app->Options()->SetIntegerValue("mumps_permuting_scaling", o.mumps_permuting_scaling);
    app->Options()->SetIntegerValue("mumps_scaling", o.mumps_scaling);
  }
  app->Options()->SetStringValue("nlp_scaling_method",
                                 o.variable_scaling.size() ? "user-scaling" : o.nlp_scaling_method);
  app->Options()->SetNumericValue("bound_relax_factor", o.bound_relax_factor);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  std::string out_file = o.output_file;
  std::filesystem::path tmp;
  if (o.derivative_test) {
    app->Options()->SetStringValue("derivative_test", o.derivative_test_second_order ? "second-order" : "first-order");
    app->Options()->SetNumericValue("derivative_test_tol", o.derivative_test_tol);
    app->Options()->SetNumericValue("derivative_test_perturbation", o.derivative_test_perturbation);
    if (out_file.empty()) {
      tmp = std::filesystem::temp_directory_path() /
            ("dircon_ipopt_" + std::to_string(::getpid()) + "_" + std::to_string(++log_counter) + ".log");
      out_file = tmp.string();
    }
  }
  if (!out_file.empty()) {
    app->Options()->SetStringValue("output_file", out_file);
    app->Options()->SetIntegerValue("file_print_level", std::max(o.print_level, 5));
  }
  Ipopt::ApplicationReturnStatus st = app->Initialize();
  if (st != Ipopt::Solve_Succeeded) {
    r.status = SolverStatus::kInvalidProblem;
    r.message = "Ipopt failed to initialize (" + ipoptName(st) + ")";
    return r;
  }
  Ipopt::SmartPtr<ProblemTNLP> nlp = new ProblemTNLP(problem, o.hessian_approximation == "exact", o.variable_scaling);
  const auto t0 = Clock::now();
  const double cpu0 = threadCpuSeconds();
  std::string escaped;  // every callback is guarded; this only catches Ipopt's own allocations
  try {
    st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  } catch (const std::exception& e) {
    escaped = e.what();
  }
  r.seconds_total = std::chrono::duration<double>(Clock::now() - t0).count();
  r.seconds_callbacks = nlp->callbackSeconds();
  r.cpu_total = threadCpuSeconds() - cpu0;
  r.cpu_callbacks = nlp->callbackCpuSeconds();
  r.status = escaped.empty() ? mapStatus(st) : SolverStatus::kInternalError;
  r.iterations = nlp->iterations();
  std::ostringstream msg;
  msg << "Ipopt returned " << (escaped.empty() ? ipoptName(st) : "an exception (" + escaped + ")") << " after "
      << r.iterations << " iterations";
  reportReturnedPoint(problem, nlp->z(), r, msg);
  if (nlp->evaluationFailures() > 0)
    msg << "; " << nlp->evaluationFailures() << " evaluation(s) failed and were reported to Ipopt (first: "
        << nlp->firstFailure() << ")";
  r.message = msg.str();
  if (o.derivative_test) {
    parseDerivativeTest(out_file, r);
    if (!tmp.empty()) std::filesystem::remove(tmp);
  }
  return r;
}

}  // namespace dircon::nlp
