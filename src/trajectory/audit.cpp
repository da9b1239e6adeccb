#include "trajectory/audit.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "multibody/constraints.h"
#include "multibody/data.h"
#include "multibody/kinematics.h"

namespace dircon::trajectory {
namespace {

using multibody::PointOnBody;

constexpr int kPointsPerProbe = 5;  ///< points on each probe segment, ends included

/// A straight segment between two body-fixed points that may hit the terrain.
struct Probe {
  std::string name;
  PointOnBody a, b;
};

PointOnBody bodyOrigin(const multibody::Model& model, int body) {
  return {model.bodies[body].name, body, Eigen::Vector3d::Zero()};  // `{}` would leave Eigen's vector uninitialised
}

/// Links, feet and soles (audit.h); virtual bodies (mass 0) are left out.
std::vector<Probe> probes(const multibody::Model& model) {
  std::vector<Probe> out;
  const auto real = [&](int b) { return b > 0 && model.bodies[b].mass > 0.0; };
  for (int b = 1; b < static_cast<int>(model.bodies.size()); ++b) {
    const int p = model.bodies[b].parent;
    if (real(b) && real(p))
      out.push_back({model.bodies[p].name + "-" + model.bodies[b].name, bodyOrigin(model, p), bodyOrigin(model, b)});
  }
  const auto& cs = model.contacts;
  for (size_t c = 0; c < cs.size(); ++c) {
    out.push_back({cs[c].name, bodyOrigin(model, cs[c].body), cs[c]});
    for (size_t e = c + 1; e < cs.size(); ++e)
      if (cs[e].body == cs[c].body) out.push_back({cs[c].name + "-" + cs[e].name, cs[c], cs[e]});
  }
  return out;
}

/// Keeps the largest value seen and where.
struct Tracker {
  AuditWorst worst;
  std::string mode;
  int segment = 0;
  double t = 0.0;
  void see(double value, const std::string& what) {
    if (!(value > worst.value)) return;
    worst.value = value;
    worst.mode = mode;
    worst.segment = segment;
    worst.t = t;
    worst.what = what;
  }
};

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

class Auditor {
 public:
  Auditor(const multibody::Model& model, const AuditOptions& o)
      : model_(model), o_(o), probes_(probes(model)), data_(model), names_(model.coordinateNames()) {
    for (int c = 0; c < kNumAuditChecks; ++c) {
      trackers_[c].worst.check = static_cast<AuditCheck>(c);
      trackers_[c].worst.tolerance = o.tolerances.of(static_cast<AuditCheck>(c));
    }
  }

  void sample(const Mode& M, const multibody::ConstraintSet& set, int segment, double t) {
    for (Tracker& tr : trackers_) tr.mode = M.name, tr.segment = segment, tr.t = t;
    const Eigen::VectorXd x = M.state.value(t);
    const int n = model_.nq();
    const Eigen::VectorXd q = x.head(n), v = x.tail(n);
    multibody::forwardKinematics(model_, data_, q, v);
    penetration();
    limits(q, v);
    contacts(M, set, M.force.value(t), v);
  }

  std::vector<AuditWorst> result() const {
    std::vector<AuditWorst> out;
    for (const Tracker& tr : trackers_) out.push_back(tr.worst);
    return out;
  }

 private:
  Tracker& track(AuditCheck c) { return trackers_[static_cast<int>(c)]; }

  void penetration() {
    for (const Probe& p : probes_) {
      const Eigen::Vector3d a = multibody::pointPosition(data_, p.a), b = multibody::pointPosition(data_, p.b);
      for (int i = 0; i < kPointsPerProbe; ++i) {
        const double s = static_cast<double>(i) / (kPointsPerProbe - 1);
        track(AuditCheck::kPenetration).see(-o_.terrain.signedDistance(a + s * (b - a)), p.name);
      }
    }
  }

  void limits(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    for (int i = 0; i < model_.nq(); ++i) {
      track(AuditCheck::kJointLimits).see(std::max(q(i) - model_.q_upper(i), model_.q_lower(i) - q(i)),
                                          names_[i] + " = " + fmt(q(i)));
      if (std::isfinite(model_.velocity_limit(i)))
        track(AuditCheck::kVelocityLimits)
            .see(std::abs(v(i)) / model_.velocity_limit(i) - 1.0,
                 names_[i] + ": |v| = " + fmt(std::abs(v(i))) + " against " + fmt(model_.velocity_limit(i)));
    }
    for (const auto& [i, b] : o_.coordinate_bounds)
      track(AuditCheck::kCoordinateBounds)
          .see(std::max(q(i) - b.second, b.first - q(i)),
               names_[i] + " = " + fmt(q(i)) + " in [" + fmt(b.first) + ", " + fmt(b.second) + "]");
  }

  /// Friction of the net force per body, and the stance drift, of the active contacts.
  void contacts(const Mode& M, const multibody::ConstraintSet& set, const Eigen::VectorXd& lambda,
                const Eigen::VectorXd& v) {
    const auto mu_it = o_.mu.find(M.name);
    std::map<int, Eigen::Vector3d> force;  // body -> net contact force (world)
    std::map<int, double> mu;              // body -> least μ of its contacts (absent: none)
    std::map<int, std::string> label;
    for (int k = 0; k < static_cast<int>(set.contacts.size()); ++k) {
      const PointOnBody& C = model_.contacts[set.contacts[k]];
      Eigen::Matrix3Xd J_WC;
      multibody::pointJacobian(model_, data_, C, J_WC);
      track(AuditCheck::kStanceDrift).see((J_WC * v).norm(), C.name);
      const int off = multibody::contactRowOffset(model_, set, k);
      Eigen::Vector3d& F = force.try_emplace(C.body, Eigen::Vector3d::Zero()).first->second;
      for (int r = 0; r < model_.pointDim(); ++r) F(model_.constraint_axes[r]) += lambda(off + r);
      label[C.body] += (label[C.body].empty() ? "" : "+") + C.name;
      if (mu_it == o_.mu.end() || !mu_it->second.count(C.name)) continue;
      const double m = mu_it->second.at(C.name);
      mu[C.body] = mu.count(C.body) ? std::min(mu[C.body], m) : m;
    }
    for (const auto& [body, F] : force) {
      const double Ft = F.head<2>().norm();
      double violation = -F.z();
      if (mu.count(body)) violation = std::max(violation, Ft - mu[body] * F.z());
      track(AuditCheck::kFriction)
          .see(violation, label[body] + ": F_t = " + fmt(Ft) + " N, F_n = " + fmt(F.z()) + " N" +
                              (mu.count(body) ? ", mu = " + fmt(mu[body]) : ""));
    }
  }

  const multibody::Model& model_;
  const AuditOptions& o_;
  std::vector<Probe> probes_;
  multibody::Data<double> data_;
  std::vector<std::string> names_;
  Tracker trackers_[kNumAuditChecks];
};

}  // namespace

/// The sample times of knot segment k of mode M (audit.h).
std::vector<double> auditSampleTimes(const Mode& M, int k, int n) {
  const double t0 = M.knot_times(k), t1 = M.knot_times(k + 1);
  const bool last = k + 2 == M.knot_times.size();
  std::vector<double> ts;
  for (int i = 0; i < n + (last ? 1 : 0); ++i) ts.push_back(i == n ? t1 : t0 + (t1 - t0) * i / n);
  for (int i = 0; i < M.state.times().size(); ++i) {
    const double tb = M.state.times()(i);
    if (tb > t0 && tb < t1) ts.push_back(tb);
  }
  std::sort(ts.begin(), ts.end());
  return ts;
}

std::string toString(AuditCheck check) {
  switch (check) {
    case AuditCheck::kPenetration: return "penetration";
    case AuditCheck::kJointLimits: return "joint_limits";
    case AuditCheck::kCoordinateBounds: return "coordinate_bounds";
    case AuditCheck::kVelocityLimits: return "velocity_limits";
    case AuditCheck::kFriction: return "friction";
    case AuditCheck::kStanceDrift: return "stance_drift";
  }
  return "?";
}

std::string auditUnit(AuditCheck check) {
  switch (check) {
    case AuditCheck::kPenetration: return "m";
    case AuditCheck::kJointLimits:
    case AuditCheck::kCoordinateBounds: return "m|rad";
    case AuditCheck::kVelocityLimits: return "1";
    case AuditCheck::kFriction: return "N";
    case AuditCheck::kStanceDrift: return "m/s";
  }
  return "";
}

double& AuditTolerances::at(AuditCheck check) {
  switch (check) {
    case AuditCheck::kPenetration: return penetration;
    case AuditCheck::kJointLimits: return joint_limits;
    case AuditCheck::kCoordinateBounds: return coordinate_bounds;
    case AuditCheck::kVelocityLimits: return velocity_limits;
    case AuditCheck::kFriction: return friction;
    case AuditCheck::kStanceDrift: break;
  }
  return stance_drift;
}

double AuditTolerances::of(AuditCheck check) const { return const_cast<AuditTolerances*>(this)->at(check); }

std::string AuditWorst::where() const {
  if (mode.empty()) return "";
  std::ostringstream os;
  os << "mode " << mode << " segment " << segment << " t = " << fmt(t) << " s: " << what;
  return os.str();
}

bool PlanAudit::ok() const { return firstFailure() < 0; }

int PlanAudit::firstFailure() const {
  for (size_t c = 0; c < checks.size(); ++c)
    if (!checks[c].ok()) return static_cast<int>(c);
  return -1;
}

PlanAudit auditPlan(const multibody::Model& model, const Trajectory& plan, const AuditOptions& options) {
  plan.checkModel("auditPlan", model);
  if (options.samples_per_segment < 1 || options.samples_per_segment > 10000)
    throw ArgumentError("auditPlan: samples_per_segment " + std::to_string(options.samples_per_segment) +
                        " is outside [1, 10000]");
  for (const auto& [i, b] : options.coordinate_bounds)
    if (i < 0 || i >= model.nq()) throw ArgumentError("auditPlan: coordinate bound index " + std::to_string(i) + " out of range");
  for (int c = 0; c < kNumAuditChecks; ++c)
    if (!(options.tolerances.of(static_cast<AuditCheck>(c)) >= 0.0))
      throw ArgumentError("auditPlan: tolerance of " + toString(static_cast<AuditCheck>(c)) + " must be >= 0");
  Auditor auditor(model, options);
  PlanAudit out;
  for (const Mode& M : plan.modes()) {
    const multibody::ConstraintSet set = multibody::makeConstraintSet(model, M.contacts);
    for (int k = 0; k + 1 < M.knot_times.size(); ++k)
      for (double t : auditSampleTimes(M, k, options.samples_per_segment)) {
        auditor.sample(M, set, k, t);
        ++out.samples;
      }
  }
  out.checks = auditor.result();
  return out;
}

}  // namespace dircon::trajectory
