#pragma once
// Solves a Problem with Ipopt (exact sparse constraint Jacobian from the
// terms; Hessian of the Lagrangian by Ipopt's limited-memory quasi-Newton by
// default, or exact from the terms' second derivatives: hessian.h).
#include <string>

#include "nlp/problem.h"
#include "nlp/solver_status.h"

namespace dircon::nlp {

struct IpoptOptions {
  double tol = 1e-8;
  double constr_viol_tol = 1e-8;
  double acceptable_tol = 1e-6;
  int max_iter = 3000;
  double max_cpu_time = 600.0;
  int print_level = 0;
  /// "limited-memory" (L-BFGS) or "exact" (LagrangianHessian, hessian.h).
  std::string hessian_approximation = "limited-memory";
  /// L-BFGS memory (Ipopt's default 6).
  int limited_memory_max_history = 6;
  std::string linear_solver = "mumps";
  /// MUMPS settings (Ipopt's option names; why these values, measured:
  /// bench/README.md, "Ipopt's linear algebra"). Ipopt enlarges the
  /// workspace and refactorises if MUMPS runs short.
  int mumps_mem_percent = 100;
  /// Ordering: 0 AMD, 2 AMF, 3 SCOTCH, 4 PORD, 5 METIS, 6 QAMD, 7 MUMPS's
  /// choice (Ipopt's default, kept: no ordering was measurably faster on
  /// biped3d, SCOTCH was slower).
  int mumps_pivot_order = 7;
  int mumps_permuting_scaling = 7;  ///< Ipopt's default
  int mumps_scaling = 77;           ///< Ipopt's default (automatic)
  std::string nlp_scaling_method = "gradient-based";
  /// Optional scale of every variable (empty: none): Ipopt iterates on
  /// z̃_i = variable_scaling_i · z_i, e.g. 1/(M g) on contact forces so that
  /// forces in newtons and angles in radians are of one size for L-BFGS.
  /// With it the objective and constraint scaling are computed here as
  /// "gradient-based" does (nlp_scaling_max_gradient = 100 on the gradients
  /// with respect to z̃ at the starting point) and passed as Ipopt's
  /// "user-scaling"; nlp_scaling_method is then ignored. Entries must be
  /// positive and finite (else kInvalidProblem).
  Eigen::VectorXd variable_scaling;
  /// Ipopt relaxes every bound by this factor while it iterates and projects
  /// back at the end, which leaves constraints next to an active bound
  /// violated by ~factor·|∂g/∂z|. 0 (the project default; Ipopt's is 1e-8)
  /// keeps the bounds exact, so that a returned point meets constr_viol_tol:
  /// src/transcription/README.md, "Bound relaxation".
  double bound_relax_factor = 0.0;
  /// Run Ipopt's first-order derivative checker; its findings are parsed
  /// into SolveResult::derivative_errors (Ipopt itself only prints them).
  bool derivative_test = false;
  /// With derivative_test: also check the Hessian (Ipopt's "second-order"
  /// test, which needs hessian_approximation "exact").
  bool derivative_test_second_order = false;
  double derivative_test_tol = 1e-5;
  double derivative_test_perturbation = 1e-7;
  /// If non-empty Ipopt's output also goes to this file.
  std::string output_file;
};

struct SolveResult {
  SolverStatus status = SolverStatus::kNotRun;
  std::string message;   ///< Ipopt's status text and our reading of it
  Eigen::VectorXd z;     ///< final iterate; a solution only if isSuccess(status)
  /// Problem::cost(z) and Problem::maxViolation(z), evaluated at the point
  /// returned in z whatever the status (NaN, never a success, if that point
  /// cannot be evaluated).
  double cost = 0.0;
  double max_violation = 0.0;
  std::string worst_constraint;
  int iterations = 0;
  double seconds_total = 0.0;      ///< wall time of the whole Ipopt call
  double seconds_callbacks = 0.0;  ///< wall time inside our f, ∇f, g, ∂g (and ∇²L) callbacks
  /// CPU time (user + system, this thread) of the whole Ipopt call and of
  /// our callbacks within it; the rest is Ipopt and its linear solver
  /// (bench/bench_dircon.cpp measures MUMPS's share separately).
  double cpu_total = 0.0;
  double cpu_callbacks = 0.0;
  int derivative_errors = -1;      ///< -1 if the derivative test was not run
  std::string derivative_report;   ///< Ipopt's derivative-checker lines
};

/// Solves the problem. Never throws on a solver failure: the status says it.
/// An evaluation that throws or gives a non-finite value inside a callback
/// is Ipopt's "evaluation failed" (Ipopt cuts the step back); the message
/// counts such failures and names the first.
SolveResult solveWithIpopt(const Problem& problem, const IpoptOptions& options = {});

}  // namespace dircon::nlp
