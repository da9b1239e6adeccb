#include "qp/solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "qp/goldfarb_idnani.h"

namespace dircon::qp {

std::string toString(Status status) {
  switch (status) {
    case Status::kOptimal: return "optimal";
    case Status::kInfeasible: return "infeasible";
    case Status::kUnbounded: return "unbounded";
    case Status::kMaxIterations: return "max_iterations";
    case Status::kNonConvex: return "non_convex";
    case Status::kInvalidInput: return "invalid_input";
    case Status::kNumericalError: return "numerical_error";
    case Status::kNotRun: return "not_run";
  }
  return "unknown";
}

namespace {

using detail::Constraint;
using detail::GoldfarbIdnani;
using detail::StandardForm;

/// Smallest and largest eigenvalue estimates of a symmetric H: LDLᵀ with
/// diagonal pivoting (exact inertia when it succeeds), else the eigensolver.
void eigenRange(const Eigen::MatrixXd& H, Eigen::LDLT<Eigen::MatrixXd>& ldlt, double& lambda_min,
                double& lambda_max) {
  ldlt.compute(H);
  if (ldlt.info() == Eigen::Success) {
    lambda_min = ldlt.vectorD().minCoeff();
    lambda_max = ldlt.vectorD().cwiseAbs().maxCoeff();
    if (lambda_min >= -1e-13 * lambda_max) return;  // semidefinite: D ≥ 0 up to round-off
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H, Eigen::EigenvaluesOnly);
  lambda_min = es.eigenvalues().minCoeff();
  lambda_max = es.eigenvalues().cwiseAbs().maxCoeff();
}

/// True if d (normalised) is a direction of recession along which f decreases:
/// Hd = 0, every equality keeps, every finite side keeps, gᵀd < 0.
bool isDescentRecession(const Problem& p, const StandardForm& form, const Eigen::VectorXd& step, double h_scale) {
  const double norm = step.norm();
  if (!(norm > 0.0)) return false;
  const Eigen::VectorXd d = step / norm;
  const double tol = 1e-8;
  if (!(p.g.dot(d) < -tol * std::max(1.0, p.g.norm()))) return false;
  if ((p.H * d).cwiseAbs().maxCoeff() > tol * h_scale) return false;
  for (const Constraint& c : form.cons) {
    const double nd = form.dot(c, d);
    if (c.equality ? std::abs(nd) > tol : nd < -tol) return false;
  }
  return true;
}

void fillSolution(const Problem& p, const StandardForm& form, const GoldfarbIdnani& gi, Result& out) {
  const int n = p.numVariables();
  out.x = gi.x();
  out.objective = p.objective(out.x);
  out.max_violation = p.maxViolation(out.x);
  out.y.setZero(p.numEqualities());
  out.z.setZero(p.numInequalities());
  out.w.setZero(p.hasBounds() ? n : 0);
  out.active_set.rows.assign(p.numInequalities(), Side::kInactive);
  out.active_set.bounds.assign(p.hasBounds() ? n : 0, Side::kInactive);
  for (size_t j = 0; j < gi.active().size(); ++j) {
    const Constraint& c = form.cons[gi.active()[j]];
    const double mult = c.sign * gi.multiplier(static_cast<int>(j)) / c.scale;
    const Side side = c.equality ? Side::kEquality : c.sign > 0 ? Side::kLower : Side::kUpper;
    switch (c.kind) {
      case Constraint::Kind::kEqRow: out.y(c.index) = mult; break;
      case Constraint::Kind::kRow:
        out.z(c.index) = mult;
        out.active_set.rows[c.index] = side;
        break;
      case Constraint::Kind::kBound:
        out.w(c.index) = mult;
        out.active_set.bounds[c.index] = side;
        break;
    }
  }
  // Equalities that were dependent (never active) are still active sets' equalities.
  for (int i = 0; i < p.numInequalities(); ++i)
    if (p.c_lo(i) == p.c_hi(i)) out.active_set.rows[i] = Side::kEquality;
  for (int i = 0; i < static_cast<int>(out.active_set.bounds.size()); ++i)
    if (p.x_lo(i) == p.x_hi(i)) out.active_set.bounds[i] = Side::kEquality;
}

}  // namespace

struct Workspace::Impl {
  StandardForm form;
  GoldfarbIdnani gi;
  Eigen::MatrixXd H_aug, H_prox;
  Eigen::VectorXd g_aug, g_k, x_k, step;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
};

Workspace::Workspace() : impl_(std::make_unique<Impl>()) {}
Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

Result solve(const Problem& p, const Settings& settings, const ActiveSet* warm) {
  Workspace ws;
  return solve(p, settings, warm, ws);
}

Result solve(const Problem& p, const Settings& settings, const ActiveSet* warm, Workspace& ws) {
  Result out;
  if (std::string m = validate(p); !m.empty()) {
    out.status = Status::kInvalidInput;
    out.message = m;
    return out;
  }
  if (warm) {
    if (std::string m = validateWarmStart(p, *warm); !m.empty()) {
      out.status = Status::kInvalidInput;
      out.message = m;
      return out;
    }
  }
  Workspace::Impl& w = *ws.impl_;
  StandardForm& form = w.form;
  form.assign(p, settings.feasibility_tol);
  if (!form.infeasible.empty()) {
    out.status = Status::kInfeasible;
    out.message = form.infeasible;
    return out;
  }
  const int n = p.numVariables();
  const int max_iterations =
      settings.max_iterations > 0 ? settings.max_iterations : 10 * (n + static_cast<int>(form.cons.size())) + 100;
  const std::vector<int> warm_ids = warm ? form.idsOf(*warm) : std::vector<int>{};

  GoldfarbIdnani& gi = w.gi;
  gi.bind(form, settings);
  auto finish = [&](Status s, int prox_rounds) {
    out.status = s;
    out.iterations += gi.iterations();
    out.warm_start_changes += gi.warmStartChanges();
    out.prox_iterations = prox_rounds;  // the rounds before the last one are already counted
    if (s == Status::kOptimal) {
      fillSolution(p, form, gi, out);
    } else {
      out.message = gi.message();
      // A numerical error still says how far its last iterate is from feasible.
      if (s == Status::kNumericalError && gi.x().size() == p.numVariables()) out.max_violation = p.maxViolation(gi.x());
    }
    return out;
  };

  // Definite H: one Goldfarb–Idnani solve.
  if (gi.factor(p.H)) return finish(gi.solve(p.g, warm_ids, max_iterations), 0);

  // Semidefinite or indefinite H.
  double lambda_min = 0.0, lambda_max = 0.0;
  eigenRange(p.H, w.ldlt, lambda_min, lambda_max);
  if (lambda_min < -settings.nonconvex_tol * std::max(lambda_max, std::numeric_limits<double>::min())) {
    std::ostringstream os;
    os << "H is not positive semidefinite: smallest eigenvalue " << lambda_min << " (largest |eigenvalue| "
       << lambda_max << ")";
    out.status = Status::kNonConvex;
    out.message = os.str();
    return out;
  }
  // H + ρ Σ n nᵀ over the equalities: same minimisers on the feasible set.
  const double rho = std::max(1.0, lambda_max);
  Eigen::MatrixXd& H_aug = w.H_aug;
  Eigen::VectorXd& g_aug = w.g_aug;
  H_aug = p.H;
  g_aug = p.g;
  form.augmentWithEqualities(rho, H_aug, g_aug);
  if (form.num_equalities > 0 && gi.factor(H_aug)) return finish(gi.solve(g_aug, warm_ids, max_iterations), 0);

  // Proximal point: x_{k+1} = argmin f + (ε/2)‖x − x_k‖², warm started.
  const double eps = settings.prox_weight * std::max(1.0, H_aug.diagonal().maxCoeff());
  Eigen::MatrixXd& H_prox = w.H_prox;
  H_prox = H_aug;
  H_prox.diagonal().array() += eps;
  if (!gi.factor(H_prox)) {
    out.status = Status::kNumericalError;
    out.message = "the Cholesky factorisation of the proximal Hessian H + ρA_eqᵀA_eq + εI failed";
    return out;
  }
  const double h_scale = std::max(1.0, lambda_max);
  Eigen::VectorXd& x_k = w.x_k;
  Eigen::VectorXd& step = w.step;
  x_k.setZero(n);
  std::vector<int> ids = warm_ids;
  for (int k = 1; k <= settings.max_prox_iterations; ++k) {
    w.g_k = g_aug - eps * x_k;
    const Status s = gi.solve(w.g_k, ids, max_iterations);
    if (s != Status::kOptimal) return finish(s, k);
    step = gi.x() - x_k;
    x_k = gi.x();
    ids = gi.activeInequalities();
    if (step.cwiseAbs().maxCoeff() <= settings.prox_tol * (1.0 + x_k.cwiseAbs().maxCoeff()))
      return finish(Status::kOptimal, k);
    out.iterations += gi.iterations();
    out.warm_start_changes += gi.warmStartChanges();
    if (k > 2 && isDescentRecession(p, form, step, h_scale)) {
      out.status = Status::kUnbounded;
      out.prox_iterations = k;
      out.message = "unbounded: H is singular and the objective decreases without bound along a feasible ray";
      return out;
    }
  }
  out.status = Status::kMaxIterations;
  out.prox_iterations = settings.max_prox_iterations;
  out.message = "proximal iteration limit " + std::to_string(settings.max_prox_iterations) +
                " reached (H is singular; the problem may be unbounded or badly scaled)";
  return out;
}

}  // namespace dircon::qp
