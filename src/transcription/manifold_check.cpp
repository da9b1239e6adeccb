#include "transcription/manifold_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "multibody/dynamics.h"

namespace dircon::transcription {
namespace mb = multibody;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

double maxAbs(const VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

/// φ's residual on every row against its definition (tangential rows
/// against their value at the mode's first knot).
VectorXd phiResidual(const ModeLayout& L, const VectorXd& phi, const VectorXd& phi_first) {
  VectorXd r(phi.size());
  for (Eigen::Index i = 0; i < phi.size(); ++i)
    r(i) = phi(i) - (L.rows[i].tangential ? phi_first(i) : L.rows[i].value);
  return r;
}

/// Keeps the worst |value| and where it was.
void keepWorst(const VectorXd& res, const std::string& where, double& worst, std::string& label) {
  if (res.size() == 0) return;
  Eigen::Index i;
  const double v = res.cwiseAbs().maxCoeff(&i);
  if (!(v <= worst)) {  // also takes NaN
    worst = v;
    label = where + " row " + std::to_string(i);
  }
}

/// One bound for every mode, floor + safety × the plan's median prediction
/// (manifold_check.h, item 2); each mode's residual against it, and the
/// headline colloc_* fields from the mode furthest over (or closest to) it.
void boundPlanWide(double median_prediction, const ManifoldCheckOptions& o, ManifoldCheck& c) {
  double worst_ratio = -1.0;
  c.colloc_prediction = median_prediction;
  c.colloc_bound = o.colloc_abs_tol + o.colloc_safety * median_prediction;
  for (ModeBetweenKnots& m : c.between) {
    m.prediction = median_prediction;
    m.bound = c.colloc_bound;
    const double ratio = m.residual / m.bound;
    if (!(ratio <= worst_ratio)) {  // also takes NaN
      worst_ratio = ratio;
      c.colloc_residual = m.residual;
      c.colloc_worst = m.worst;
    }
  }
}

/// Every row of x_0 − M x_end that addPeriodicity recorded (periodic.h).
void checkPeriodicity(const Transcription& tr, const VectorXd& z, ManifoldCheck& c) {
  const auto& P = tr.periodicity();
  c.checked_periodic = P.has_value();
  if (!P) return;
  VectorXd local(P->vars.size());
  for (size_t i = 0; i < P->vars.size(); ++i) local(i) = z(P->vars[i]);
  const VectorXd r = P->A * local;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    if (!(std::abs(r(i)) <= c.periodic_residual)) {  // also takes NaN
      c.periodic_residual = std::abs(r(i));
      c.periodic_worst = "x_0 - M x_end row " + P->row_names[i];
    }
}

}  // namespace

std::string ManifoldCheck::summary() const {
  std::ostringstream s;
  s << "knot residual " << knot_residual << " (tol " << knot_tol_used << (knot_worst.empty() ? "" : ", " + knot_worst)
    << ")";
  if (checked_between)
    s << "; between knots |phi| " << colloc_residual << " (bound " << colloc_bound << " = floor + safety x median "
      << "prediction " << colloc_prediction << (colloc_worst.empty() ? "" : ", " + colloc_worst) << ")";
  if (checked_periodic)
    s << "; periodicity |x_0 - M x_end| " << periodic_residual << " (tol " << periodic_tol_used
      << (periodic_worst.empty() ? "" : ", " + periodic_worst) << ")";
  s << "; gamma max " << gamma_max << ", velocity ratio " << gamma_velocity_ratio << " (tol " << gamma_tol_used << ")";
  return s.str();
}

ManifoldCheck checkManifold(const Transcription& tr, const VectorXd& z, const ManifoldCheckOptions& o) {
  checkSize("checkManifold", "z", z.size(), tr.problem().numVariables());
  const mb::Model& model = tr.model();
  const Method method = tr.method();
  const bool hs = method == Method::kDircon || method == Method::kNaiveHermiteSimpson;
  const bool baumgarte = method == Method::kBaumgarteHermiteSimpson;
  const double a_bg = tr.options().baumgarte_rate;
  ManifoldCheck c;
  c.knot_tol_used = o.knot_tol;
  c.gamma_tol_used = o.gamma_tol;
  c.periodic_tol_used = o.periodic_tol;
  c.checked_between = !baumgarte;
  std::vector<double> predictions;  // p_k of every segment of the plan
  mb::Data<double> data(model);
  const int n = model.nv();
  for (int j = 0; j < tr.numModes(); ++j) {
    const ModeLayout& L = tr.layout(j);
    if (L.d == 0) continue;
    const ModeTrajectory T = tr.extract(j, z);
    const std::string mode = "mode '" + tr.modeSpec(j).name + "'";
    const double h = T.h;
    // Knots: every row of what the method imposes.
    MatrixXd A(n, L.K);  // knot accelerations f̄(x_k, u_k, λ_k)
    std::vector<MatrixXd> J_knot(L.K);
    VectorXd phi_first;
    double v_scale = o.v_floor;
    for (int k = 0; k < L.K; ++k) {
      const VectorXd q = T.x.col(k).head(n), v = T.x.col(k).tail(n);
      A.col(k) = mb::forwardDynamics(model, data, L.set, q, v, T.u.col(k), T.lambda.col(k));
      VectorXd phi, Jdotv;
      mb::constraintKinematics<double>(model, data, L.set, &phi, &J_knot[k], &Jdotv);
      if (k == 0) phi_first = phi;
      const MatrixXd& J = J_knot[k];
      v_scale = std::max(v_scale, maxAbs(v));
      const std::string at = mode + " knot " + std::to_string(k) + ": ";
      const VectorXd phi_res = phiResidual(L, phi, phi_first);
      if (!baumgarte) keepWorst(phi_res, at + "phi", c.knot_residual, c.knot_worst);
      if (hs) {
        keepWorst(J * v, at + "psi", c.knot_residual, c.knot_worst);
        keepWorst(Jdotv + J * A.col(k), at + "alpha", c.knot_residual, c.knot_worst);
      }
      if (baumgarte) {
        VectorXd r = Jdotv + J * A.col(k) + 2.0 * a_bg * (J * v);
        for (int i = 0; i < L.d; ++i)
          if (!L.rows[i].tangential) r(i) += a_bg * a_bg * phi_res(i);
        keepWorst(r, at + "baumgarte alpha", c.knot_residual, c.knot_worst);
      }
    }
    // Between the knots: φ at the collocation point (or chord midpoint).
    ModeBetweenKnots between;
    between.mode = tr.modeSpec(j).name;
    for (int k = 0; k + 1 < L.K && !baumgarte; ++k) {
      const VectorXd q_mid = hs ? VectorXd(T.x_c.col(k).head(n))
                                : VectorXd(0.5 * (T.x.col(k).head(n) + T.x.col(k + 1).head(n)));
      mb::forwardKinematics(model, data, q_mid);
      VectorXd phi;
      MatrixXd J;
      mb::constraintKinematics<double>(model, data, L.set, &phi, &J, nullptr);
      keepWorst(phiResidual(L, phi, phi_first), mode + " segment " + std::to_string(k) + ": phi", between.residual,
                between.worst);
      if (hs && L.K >= 3) {
        const int i = std::clamp(k, 1, L.K - 2);  // second difference of the knot accelerations
        const VectorXd q4 = (A.col(i + 1) - 2.0 * A.col(i) + A.col(i - 1)) / (h * h);
        between.predictions.push_back(std::pow(h, 4) / 384.0 * maxAbs(J * q4));
        predictions.push_back(between.predictions.back());
      } else if (!hs) {
        between.predictions.push_back(h * h / 8.0 * maxAbs(J * A.col(k + 1)));
        predictions.push_back(between.predictions.back());
      }
    }
    if (!baumgarte) c.between.push_back(std::move(between));
    // DIRCON's velocity correction.
    for (int k = 0; k + 1 < L.K && method == Method::kDircon; ++k) {
      const VectorXd g = T.gamma_c.col(k);
      c.gamma_max = std::max(c.gamma_max, maxAbs(g));
      c.gamma_velocity_ratio = std::max(c.gamma_velocity_ratio, maxAbs(J_knot[k].transpose() * g) / v_scale);
    }
  }
  // Jumps (eqs. 15-16): q⁺ = q⁻; with an impact H(q⁻)(v⁺ − v⁻) = J(q⁻)ᵀΛ and
  // every row of J(q⁺) v⁺ = 0, else v⁺ = v⁻.
  for (int i = 0; i < tr.numJumps(); ++i) {
    const JumpLayout& jl = tr.jump(i);
    const ModeLayout& A = tr.layout(jl.to - 1);
    const ModeLayout& L = tr.layout(jl.to);
    const VectorXd x_minus = z.segment(A.x[A.K - 1], 2 * n), x_plus = z.segment(L.x[0], 2 * n);
    const std::string at = "jump into mode '" + tr.modeSpec(jl.to).name + "': ";
    keepWorst(x_plus.head(n) - x_minus.head(n), at + "q continuity", c.knot_residual, c.knot_worst);
    if (!jl.impact) {
      keepWorst(x_plus.tail(n) - x_minus.tail(n), at + "v continuity", c.knot_residual, c.knot_worst);
      continue;
    }
    mb::forwardKinematics(model, data, VectorXd(x_minus.head(n)));
    const MatrixXd H = mb::massMatrix(model, data);
    MatrixXd J;
    mb::constraintKinematics<double>(model, data, L.set, nullptr, &J, nullptr);
    const VectorXd r = H * (x_plus.tail(n) - x_minus.tail(n)) - J.transpose() * tr.impulse(i, z);
    // Relative to the momentum scale, as the impulse map's rows are momenta.
    const double p_scale = std::max(1.0, maxAbs(H * x_minus.tail(n)));
    keepWorst(r / p_scale, at + "impact map (relative)", c.knot_residual, c.knot_worst);
    mb::forwardKinematics(model, data, VectorXd(x_plus.head(n)));
    mb::constraintKinematics<double>(model, data, L.set, nullptr, &J, nullptr);
    keepWorst(J * x_plus.tail(n), at + "post-impact psi", c.knot_residual, c.knot_worst);
  }
  boundPlanWide(median(predictions), o, c);
  checkPeriodicity(tr, z, c);
  return c;
}

nlp::SolverStatus applyCheck(nlp::SolverStatus s, const ManifoldCheck& c) {
  if (s != nlp::SolverStatus::kSolved && s != nlp::SolverStatus::kSolvedToAcceptableLevel) return s;
  if (!c.knots_ok()) return nlp::SolverStatus::kConstraintViolated;
  if (!c.periodic_ok()) return nlp::SolverStatus::kNotPeriodic;
  if (!c.between_ok()) return nlp::SolverStatus::kOffManifoldBetweenKnots;
  return s;
}

nlp::SolveResult solveAndCheck(const Transcription& tr, const nlp::IpoptOptions& ipopt, const ManifoldCheckOptions& options,
                          ManifoldCheck* check) {
  nlp::SolveResult r = nlp::solveWithIpopt(tr.problem(), ipopt);
  if (r.z.size() != tr.problem().numVariables()) return r;  // Ipopt gave no iterate: nothing to check
  const ManifoldCheck c = checkManifold(tr, r.z, options);
  if (check) *check = c;
  const nlp::SolverStatus checked = applyCheck(r.status, c);
  if (checked != r.status) r.message += " | rejected by the manifold check: " + c.summary();
  r.status = checked;
  return r;
}

}  // namespace dircon::transcription
