#pragma once
// The dense audit of a plan between its knots (issue 18): the transcription
// imposes its constraints at the knots (and a few at the collocation
// points), but a robot follows the whole interpolant. The audit samples the
// plan's own interpolation (cubic Hermite state, first-order-hold input,
// linear forces; trajectory.h) at `samples_per_segment` + 1 evenly spaced
// times of every knot segment plus every breakpoint of the state spline
// (the collocation points), and reports the worst value of each check with
// where it occurs. Design notes and measured results: src/trajectory/README.md.
//
// Checks (AuditCheck), each a violation ≥ 0 (0: satisfied):
//   penetration        depth [m] of any probe point inside the terrain solid
//                      (Terrain::signedDistance: the step is a box, not only
//                      its top face). Probes: every contact point, the links
//                      (the segment between a body's origin and each child
//                      body's origin: thighs, shins, arms), the feet (body
//                      origin to each of its contact points) and the soles
//                      (between the contact points of one body), 5 points on
//                      each segment;
//   joint_limits       q_i outside the model's [q_lower, q_upper] [m|rad];
//   coordinate_bounds  q_i outside the extra bounds of AuditOptions [m|rad];
//   velocity_limits    |v_i| / v_limit_i − 1 (relative excess over the
//                      URDF's velocity limits) [1];
//   friction           per body carrying active contacts, the net contact
//                      force F = Σ λ_i (world): max(|F_t| − μ F_n, −F_n) [N].
//                      The net force of one rigid body is unique even where
//                      its corners' λ are not (J(q)ᵀλ is, and each foot is
//                      reached by its own chain), so this needs no
//                      redistribution: it is the necessary condition for
//                      some redistribution over the corners to lie in the
//                      cones (the centre of pressure is not checked). μ is
//                      the least of the body's contacts' (AuditOptions::mu);
//                      bodies without one get only F_n ≥ 0;
//   stance_drift       |ṗ_C| = |J_C(q) v| of each active contact point [m/s].
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "multibody/model.h"
#include "multibody/terrain.h"
#include "trajectory/trajectory.h"

namespace dircon::trajectory {

enum class AuditCheck { kPenetration, kJointLimits, kCoordinateBounds, kVelocityLimits, kFriction, kStanceDrift };
inline constexpr int kNumAuditChecks = 6;
inline constexpr AuditCheck kAuditChecks[kNumAuditChecks] = {
    AuditCheck::kPenetration,    AuditCheck::kJointLimits, AuditCheck::kCoordinateBounds,
    AuditCheck::kVelocityLimits, AuditCheck::kFriction,    AuditCheck::kStanceDrift};
/// "penetration", "joint_limits", "coordinate_bounds", "velocity_limits", "friction", "stance_drift".
std::string toString(AuditCheck check);
/// The unit of a check's value ("m", "m|rad", "1", "N", "m/s").
std::string auditUnit(AuditCheck check);

struct AuditTolerances {
  double penetration = 1e-3;        ///< m (issue 18: ≤ 1 mm)
  double joint_limits = 1e-3;       ///< m|rad (≤ 1 mrad)
  double coordinate_bounds = 1e-3;  ///< m|rad
  double velocity_limits = 0.01;    ///< relative (limits exceeded by ≤ 1 %)
  double friction = 1.0;            ///< N (README: measured choice)
  double stance_drift = 0.01;       ///< m/s (README: measured choice)
  double of(AuditCheck check) const;
  double& at(AuditCheck check);
};

struct AuditOptions {
  multibody::Terrain terrain = multibody::Terrain::flat();
  int samples_per_segment = 40;  ///< evenly spaced intervals per knot segment (≥ 1)
  /// Extra bounds on coordinates (e.g. a config's coordinate_bounds), index -> [min, max].
  std::map<int, std::pair<double, double>> coordinate_bounds;
  /// Friction coefficient per mode name, then per contact name; a contact
  /// absent from its mode's map has no cone (only F_n ≥ 0 is checked).
  std::map<std::string, std::map<std::string, double>> mu;
  AuditTolerances tolerances;
};

/// The worst sample of one check.
struct AuditWorst {
  AuditCheck check = AuditCheck::kPenetration;
  double value = 0.0;      ///< the largest violation (0 if none)
  double tolerance = 0.0;
  std::string mode;        ///< where: mode name, knot segment k, time, and what
  int segment = -1;        ///< (a probe, a coordinate, a body); empty if value is 0
  double t = 0.0;
  std::string what;
  bool ok() const { return value <= tolerance; }
  /// "mode <m> segment <k> t = <t> s: <what>".
  std::string where() const;
};

struct PlanAudit {
  std::vector<AuditWorst> checks;  ///< one per AuditCheck, in enum order
  int samples = 0;                 ///< sample times evaluated
  const AuditWorst& of(AuditCheck check) const { return checks.at(static_cast<int>(check)); }
  bool ok() const;
  /// The first failed check, or none (AuditCheck cast to int, −1 if ok()).
  int firstFailure() const;
};

/// The sample times of knot segment k of mode M: n + 1 evenly spaced
/// (the segment's end only in the mode's last segment, else it is the next
/// segment's start) plus the state breakpoints inside it, increasing.
std::vector<double> auditSampleTimes(const Mode& M, int k, int n);

/// Audits `plan` (a plan of `model`: Trajectory::checkModel, else
/// ArgumentError). ArgumentError for samples_per_segment < 1 or > 10000,
/// a coordinate bound index outside [0, nq) or a negative tolerance.
PlanAudit auditPlan(const multibody::Model& model, const Trajectory& plan, const AuditOptions& options);

}  // namespace dircon::trajectory
