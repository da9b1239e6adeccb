#include "sim/contact.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/check.h"
#include "common/error.h"
#include "multibody/dynamics.h"
#include "multibody/impact_map.h"
#include "sim/force_distribution.h"

namespace dircon::sim {

using multibody::Data;
using multibody::Model;

const char* toString(ContactState state) {
  switch (state) {
    case ContactState::kOff: return "off";
    case ContactState::kStick: return "stick";
    case ContactState::kSlide: return "slide";
  }
  return "unknown";
}

std::string describe(const Model& model, const Mode& mode) {
  std::ostringstream os;
  for (size_t c = 0; c < mode.size() && c < model.contacts.size(); ++c) {
    if (c) os << ' ';
    os << model.contacts[c].name << ':' << toString(mode[c].state);
    if (mode[c].state == ContactState::kSlide)
      os << '(' << mode[c].slip_W.x() << ',' << mode[c].slip_W.y() << ')';
  }
  return os.str();
}

void checkContactOptions(const char* where, const ContactOptions& o) {
  auto bad = [&](const std::string& what) {
    throw ArgumentError(std::string(where) + ": argument 'contact': " + what);
  };
  if (!(o.mu >= 0.0) || !std::isfinite(o.mu)) bad("mu must be >= 0 and finite");
  if (!(o.gap_tolerance > 0.0) || !std::isfinite(o.gap_tolerance)) bad("gap_tolerance must be positive and finite");
  if (!(o.velocity_tolerance > 0.0) || !std::isfinite(o.velocity_tolerance))
    bad("velocity_tolerance must be positive and finite");
  if (!(o.acceleration_tolerance > 0.0) || !std::isfinite(o.acceleration_tolerance))
    bad("acceleration_tolerance must be positive and finite");
  if (!(o.force_tolerance > 0.0) || !std::isfinite(o.force_tolerance)) bad("force_tolerance must be positive and finite");
  if (!std::isfinite(o.terrain.z0) || !std::isfinite(o.terrain.step_x) || !std::isfinite(o.terrain.step_height))
    bad("terrain parameters must be finite");
}

integration::StepperMode stepperMode(const Model& model, const Mode& mode, double mu) {
  checkSize("stepperMode", "mode", static_cast<Eigen::Index>(mode.size()),
            static_cast<Eigen::Index>(model.contacts.size()));
  integration::StepperMode m;
  m.set.loops = true;
  for (size_t c = 0; c < mode.size(); ++c) {
    if (mode[c].state == ContactState::kOff) continue;
    if (mode[c].state == ContactState::kSlide)
      m.sliding.push_back({static_cast<int>(m.set.contacts.size()), -mu * mode[c].slip_W});
    m.set.contacts.push_back(static_cast<int>(c));
  }
  return m;
}

std::vector<PointState> pointStates(const Model& model, Data<double>& data, const ContactOptions& options,
                                    const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  multibody::forwardKinematics(model, data, q, v);
  std::vector<PointState> out(model.contacts.size());
  for (size_t c = 0; c < model.contacts.size(); ++c) {
    const auto& C = model.contacts[c];
    out[c].p_W = multibody::pointPosition(data, C);
    out[c].v_W = multibody::pointVelocity<double>(data.V_W[C.body], out[c].p_W);
    out[c].gap = options.terrain.gap<double>(out[c].p_W);
  }
  return out;
}

Eigen::Vector3d tangential(const Model& model, const Eigen::Vector3d& a_W) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (int axis : model.constraint_axes)
    if (axis != 2) t(axis) = a_W(axis);
  return t;
}

std::vector<Eigen::Vector3d> contactForces(const Model& model, const Mode& mode, const Eigen::VectorXd& lambda) {
  std::vector<Eigen::Vector3d> f(model.contacts.size(), Eigen::Vector3d::Zero());
  const integration::StepperMode sm = stepperMode(model, mode, 0.0);
  for (size_t k = 0; k < sm.set.contacts.size(); ++k) {
    const int off = multibody::contactRowOffset(model, sm.set, static_cast<int>(k));
    for (int a = 0; a < model.pointDim(); ++a) f[sm.set.contacts[k]](model.constraint_axes[a]) = lambda(off + a);
  }
  return f;
}

namespace {
double weightScale(const Model& model) { return model.totalMass() * std::max(model.gravity_W.norm(), 1.0); }
}  // namespace

std::vector<Eigen::Vector3d> modeContactForces(const Model& model, Data<double>& data, const ContactOptions& options,
                                               const Mode& mode, const Eigen::VectorXd& lambda) {
  const integration::StepperMode sm = stepperMode(model, mode, options.mu);
  const double tol = options.force_tolerance * weightScale(model);
  return contactForces(model, mode, admissibleForces(model, data, sm, options.mu, lambda, tol));
}

namespace {

/// One choice for one candidate contact.
struct Option {
  ContactState state = ContactState::kOff;
  Eigen::Vector3d e = Eigen::Vector3d::Zero();  ///< slip direction (kSlide)
  bool from_rest = false;                       ///< kSlide starting at zero tangential velocity
};

Option stick() { return {ContactState::kStick, Eigen::Vector3d::Zero(), false}; }
Option off() { return {ContactState::kOff, Eigen::Vector3d::Zero(), false}; }
Option slide(const Eigen::Vector3d& e, bool from_rest) { return {ContactState::kSlide, e, from_rest}; }

/// Calls visit(choice) for every combination of the candidates' options in
/// lexicographic order (candidate 0 most significant) until it returns true.
template <class Visit>
bool enumerate(const std::vector<std::vector<Option>>& options, Visit visit) {
  const size_t k = options.size();
  std::vector<size_t> digit(k, 0);
  for (;;) {
    std::vector<const Option*> choice(k);
    for (size_t i = 0; i < k; ++i) choice[i] = &options[i][digit[i]];
    if (visit(choice)) return true;
    size_t i = k;
    while (i > 0) {
      --i;
      if (++digit[i] < options[i].size()) break;
      digit[i] = 0;
      if (i == 0) return false;
    }
    if (k == 0) return false;
  }
}

/// f_n ≥ -tol and ‖f_t‖ ≤ μ f_n + tol: a force (or impulse) in the cone.
bool inCone(const Model& model, const Eigen::Vector3d& f_W, double mu, double tol) {
  return f_W.z() >= -tol && tangential(model, f_W).norm() <= mu * f_W.z() + tol;
}

void refuseTooMany(const char* where, const Model& model, size_t k) {
  if (static_cast<int>(k) <= kMaxCandidates) return;
  std::ostringstream os;
  os << where << ": " << k << " contacts of model '" << model.name << "' touch the terrain at once, more than "
     << kMaxCandidates << " (the enumeration would be 3^" << k << ")";
  throw ArgumentError(os.str());
}

/// Slide directions for a point at rest: ±x (planar) or against the given
/// sticking tangential force (spatial).
std::vector<Option> slidesFromRest(const Model& model, const Eigen::Vector3d& stick_force_t, double tol) {
  std::vector<Option> out;
  if (model.planar()) {
    out.push_back(slide(Eigen::Vector3d::UnitX(), true));
    out.push_back(slide(-Eigen::Vector3d::UnitX(), true));
  } else if (stick_force_t.norm() > tol) {
    out.push_back(slide(-stick_force_t.normalized(), true));
  }
  return out;
}

Mode modeOf(size_t n_contacts, const std::vector<int>& cand, const std::vector<const Option*>& choice) {
  Mode m(n_contacts);
  for (size_t i = 0; i < cand.size(); ++i) m[cand[i]] = {choice[i]->state, choice[i]->e};
  return m;
}

}  // namespace

namespace {

/// One impact mode solved: v⁺ and the contacts' impulses.
struct ImpactTrial {
  Eigen::VectorXd v_plus;
  std::vector<Eigen::Vector3d> P;
};

/// The pre-impact point and what every trial of one impact shares.
struct ImpactPoint {
  const Eigen::VectorXd& q;
  const Eigen::VectorXd& v_minus;
  const Eigen::VectorXd& tau_ext;
  const Eigen::MatrixXd& H;  ///< mass matrix at q
  const Eigen::VectorXd& f;  ///< H v⁻ + τ_ext
  double mu, tol;            ///< friction coefficient, impulse tolerance
};

/// A mode without sliding contacts is the plastic impact of its set, the
/// impact map of eq. (16) (multibody/impact_map.h). A sliding contact holds
/// only its normal row and pushes along its Coulomb force row (W ≠ G), the
/// simulator's own law: the held-rows KKT solve of integration::solveHeld.
ImpactTrial solveImpactMode(const Model& model, Data<double>& data, const ImpactPoint& at, const Mode& m) {
  const integration::StepperMode sm = stepperMode(model, m, at.mu);
  ImpactTrial trial;
  Eigen::VectorXd lambda;
  if (sm.sliding.empty()) {
    multibody::ImpactMapResult<double> impact =
        multibody::impactMap(model, data, sm.set, at.q, at.v_minus, &at.tau_ext);
    trial.v_plus = std::move(impact.v_plus);
    lambda = std::move(impact.impulse);
  } else {
    Eigen::MatrixXd J;
    multibody::constraintKinematics<double>(model, data, sm.set, nullptr, &J, nullptr);
    const integration::HeldRows held = integration::heldRows(model, sm, J);
    const integration::HeldSolution sol = integration::solveHeld(at.H, held, at.f, Eigen::VectorXd::Zero(held.G.rows()));
    trial.v_plus = sol.x;
    lambda = integration::fullForces(model, sm, held, sol.force);
  }
  trial.P = contactForces(model, m, admissibleForces(model, data, sm, at.mu, lambda, at.tol));
  return trial;
}

/// Spatial sliding impacts: the slip direction e of every sliding candidate
/// is iterated to the direction of its post-impact slip, e ← v⁺_t / ‖v⁺_t‖
/// (the pre-impact slip is only the first guess), until no direction moves
/// by more than 1e-12 or kMaxSlipIterations. A point whose slip vanishes
/// keeps its direction.
constexpr int kMaxSlipIterations = 100;

ImpactTrial alignSlipDirections(const Model& model, Data<double>& data, const ImpactPoint& at,
                                const std::vector<int>& cand, const std::vector<Eigen::Matrix3Xd>& Jc, double vtol,
                                Mode& m) {
  ImpactTrial trial = solveImpactMode(model, data, at, m);
  if (model.planar()) return trial;
  for (int it = 0; it < kMaxSlipIterations; ++it) {
    double moved = 0.0;
    for (size_t i = 0; i < cand.size(); ++i) {
      ContactMode& c = m[cand[i]];
      if (c.state != ContactState::kSlide) continue;
      const Eigen::Vector3d vt = tangential(model, Jc[i] * trial.v_plus);
      if (vt.norm() <= vtol) continue;
      moved = std::max(moved, (vt.normalized() - c.slip_W).norm());
      c.slip_W = vt.normalized();
    }
    if (moved <= 1e-12) break;
    trial = solveImpactMode(model, data, at, m);
  }
  return trial;
}

/// The impact complementarity conditions of contact.h for one trial.
bool impactConsistent(const Model& model, const std::vector<int>& cand, const std::vector<Eigen::Matrix3Xd>& Jc,
                      const Mode& m, const ImpactTrial& trial, double mu, double tol, double vtol) {
  for (size_t i = 0; i < cand.size(); ++i) {
    const Eigen::Vector3d vc = Jc[i] * trial.v_plus;
    const Eigen::Vector3d& Pc = trial.P[cand[i]];
    switch (m[cand[i]].state) {
      case ContactState::kStick:
        if (!inCone(model, Pc, mu, tol)) return false;
        break;
      case ContactState::kSlide:
        if (Pc.z() < -tol || tangential(model, vc).dot(m[cand[i]].slip_W) < -vtol) return false;
        break;
      case ContactState::kOff:
        if (vc.z() < -vtol) return false;
        break;
    }
  }
  return true;
}

/// Impact options of each touching contact: stick, slide (planar ±x;
/// spatial along the pre-impact slip, refined by alignSlipDirections), off.
std::vector<std::vector<Option>> impactOptions(const Model& model, const std::vector<PointState>& ps,
                                               const std::vector<int>& cand, double vtol) {
  std::vector<std::vector<Option>> opts;
  for (int c : cand) {
    std::vector<Option> o{stick()};
    if (model.planar()) {
      o.push_back(slide(Eigen::Vector3d::UnitX(), false));
      o.push_back(slide(-Eigen::Vector3d::UnitX(), false));
    } else {
      const Eigen::Vector3d vt = tangential(model, ps[c].v_W);
      if (vt.norm() > vtol) o.push_back(slide(vt.normalized(), false));
    }
    o.push_back(off());
    opts.push_back(o);
  }
  return opts;
}

std::string noImpactMessage(const Model& model, const std::vector<int>& cand, const std::vector<PointState>& ps) {
  std::ostringstream os;
  os << "solveImpact: no stick/slide/off choice of the " << cand.size() << " touching contacts of model '"
     << model.name << "' satisfies the impact complementarity conditions; pre-impact contact velocities (m/s):";
  for (int c : cand)
    os << ' ' << model.contacts[c].name << " (" << ps[c].v_W.x() << ", " << ps[c].v_W.y() << ", " << ps[c].v_W.z()
       << ')';
  return os.str();
}

}  // namespace

ImpactResult solveImpact(const Model& model, Data<double>& data, const ContactOptions& options,
                         const Eigen::VectorXd& q, const Eigen::VectorXd& v_minus, const Eigen::VectorXd& tau_ext) {
  const char* where = "solveImpact";
  checkSize(where, "q", q.size(), model.nq());
  checkSize(where, "v_minus", v_minus.size(), model.nv());
  checkSize(where, "tau_ext", tau_ext.size(), model.nv());
  checkFinite(where, "q", q);
  checkFinite(where, "v_minus", v_minus);
  checkFinite(where, "tau_ext", tau_ext);
  const std::vector<PointState> ps = pointStates(model, data, options, q, v_minus);
  multibody::massMatrix(model, data);
  const Eigen::MatrixXd H = data.H;
  std::vector<int> cand;
  std::vector<Eigen::Matrix3Xd> Jc;
  for (size_t c = 0; c < ps.size(); ++c) {
    if (ps[c].gap > options.gap_tolerance) continue;
    cand.push_back(static_cast<int>(c));
    Eigen::Matrix3Xd J(3, model.nv());
    multibody::pointJacobian(model, data, model.contacts[c], J);
    Jc.push_back(J);
  }
  refuseTooMany(where, model, cand.size());
  const double vtol = options.velocity_tolerance;
  const Eigen::VectorXd f = H * v_minus + tau_ext;
  const double tol = options.force_tolerance * std::max(weightScale(model), f.lpNorm<Eigen::Infinity>());
  const ImpactPoint at{q, v_minus, tau_ext, H, f, options.mu, tol};
  ImpactResult res;
  res.ok = enumerate(impactOptions(model, ps, cand, vtol), [&](const std::vector<const Option*>& choice) {
    Mode m = modeOf(model.contacts.size(), cand, choice);
    const ImpactTrial trial = alignSlipDirections(model, data, at, cand, Jc, vtol, m);
    if (!impactConsistent(model, cand, Jc, m, trial, at.mu, at.tol, vtol)) return false;
    res.v_plus = trial.v_plus;
    res.impulse_W = trial.P;
    res.mode = m;
    return true;
  });
  if (!res.ok) res.message = noImpactMessage(model, cand, ps);
  return res;
}

ModeChoice chooseMode(const Model& model, Data<double>& data, const ContactOptions& options, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& v, const Eigen::VectorXd& u, const Mode& current, int trigger,
                      bool prefer_current) {
  const char* where = "chooseMode";
  checkSize(where, "current", static_cast<Eigen::Index>(current.size()),
            static_cast<Eigen::Index>(model.contacts.size()));
  const std::vector<PointState> ps = pointStates(model, data, options, q, v);
  const double vtol = options.velocity_tolerance, atol = options.acceleration_tolerance;
  const double ftol = options.force_tolerance * weightScale(model);
  const double mu = options.mu;
  std::vector<int> cand;
  std::vector<Eigen::Matrix3Xd> Jc;
  std::vector<Eigen::Vector3d> Jdotv_c;
  for (size_t c = 0; c < ps.size(); ++c) {
    const bool touching = ps[c].gap <= options.gap_tolerance && ps[c].v_W.z() <= vtol;
    if (!touching && current[c].state == ContactState::kOff) continue;
    cand.push_back(static_cast<int>(c));
    Eigen::Matrix3Xd J(3, model.nv());
    multibody::pointJacobian(model, data, model.contacts[c], J);
    Jc.push_back(J);
    Jdotv_c.push_back(multibody::pointBiasAcceleration(data, model.contacts[c]));
  }
  refuseTooMany(where, model, cand.size());
  // Sticking tangential forces of the all-stick mode (spatial slide directions).
  std::vector<Eigen::Vector3d> stick_ft(cand.size(), Eigen::Vector3d::Zero());
  if (!model.planar() && !cand.empty()) {
    Mode all(model.contacts.size());
    for (int c : cand) all[c].state = ContactState::kStick;
    const auto acc = integration::modeDynamics(model, data, stepperMode(model, all, mu), q, v, u);
    const auto F = modeContactForces(model, data, options, all, acc.lambda);
    for (size_t i = 0; i < cand.size(); ++i) stick_ft[i] = tangential(model, F[cand[i]]);
  }
  std::vector<std::vector<Option>> opts;
  for (size_t i = 0; i < cand.size(); ++i) {
    const int c = cand[i];
    std::vector<Option> o;
    const Eigen::Vector3d vt = tangential(model, ps[c].v_W);
    if (vt.norm() > vtol) {
      o = {slide(vt.normalized(), false), off()};
    } else {
      o.push_back(stick());
      for (const Option& s : slidesFromRest(model, stick_ft[i], ftol)) o.push_back(s);
      o.push_back(off());
    }
    const auto is_current = [&](const Option& x) {
      return x.state == current[c].state && (x.state != ContactState::kSlide || x.e.dot(current[c].slip_W) > 0.0);
    };
    if (c == trigger) {
      // The old state last: the root says it just ended.
      std::stable_partition(o.begin(), o.end(), [&](const Option& x) { return !is_current(x); });
    } else if (prefer_current) {
      std::stable_partition(o.begin(), o.end(), is_current);
    }
    opts.push_back(o);
  }
  ModeChoice res;
  res.ok = enumerate(opts, [&](const std::vector<const Option*>& choice) {
    const Mode m = modeOf(model.contacts.size(), cand, choice);
    const auto acc = integration::modeDynamics(model, data, stepperMode(model, m, mu), q, v, u);
    const std::vector<Eigen::Vector3d> F = modeContactForces(model, data, options, m, acc.lambda);
    for (size_t i = 0; i < cand.size(); ++i) {
      const Eigen::Vector3d a = Jc[i] * acc.vdot + Jdotv_c[i];
      const Eigen::Vector3d& Fc = F[cand[i]];
      switch (choice[i]->state) {
        case ContactState::kStick:
          if (!inCone(model, Fc, mu, ftol)) return false;
          break;
        case ContactState::kSlide:
          if (Fc.z() < -ftol) return false;
          if (choice[i]->from_rest && tangential(model, a).dot(choice[i]->e) < -atol) return false;
          break;
        case ContactState::kOff:
          if (ps[cand[i]].gap <= options.gap_tolerance && std::abs(ps[cand[i]].v_W.z()) <= vtol && a.z() < -atol)
            return false;
          break;
      }
    }
    res.mode = m;
    return true;
  });
  if (!res.ok) {
    std::ostringstream os;
    os << where << ": no stick/slide/off choice of the " << cand.size() << " candidate contacts of model '"
       << model.name << "' is consistent with the constrained accelerations (current mode: "
       << describe(model, current) << ")";
    res.message = os.str();
  }
  return res;
}

}  // namespace dircon::sim
