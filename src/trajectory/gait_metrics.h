#pragma once
// Gait quality of a plan (issue 18, "Gait quality, measured"), from the
// plan's own interpolation (trajectory.h) and the model, sampled as the
// audit samples it (audit.h: auditSampleTimes). Definitions, one line each
// (src/trajectory/README.md, "Gait metrics", has the longer form):
//   foot                 a body carrying ≥ 2 model contacts (soles), or GaitOptions::feet
//   step                 a foot touching down: no active contact before a jump, ≥ 1 after
//   cadence              60 · steps / plan duration [steps/min]
//   step_length          mean over steps of (p_land − p_stance)_x, foot body origins at the jump [m]
//   step_width           mean over steps of |(p_land − p_stance)_y| (p_stance: mean of the other feet in contact) [m];
//                        NaN for a planar model (its y offsets are not motion)
//   advance_per_step     displacement of GaitOptions::forward_coordinate over the plan / steps [m]
//   swing                a maximal interval of the plan in which a foot has no active contact
//   swing_apex_clearance min over swings of the max over the swing of the foot's height [m]
//   midswing_clearance   min over swings of the foot's height at the swing's middle time [m]
//   foot height          min over the foot's contact points of the terrain gap p_z − h(p_x, p_y) [m]
//   touchdown speed      of each contact added at a jump, at the pre-impact state: ṗ_C = J_C(q) v⁻,
//                        normal −n·ṗ_C (> 0 approaching) and tangential |ṗ_C − (n·ṗ_C) n| [m/s]
//   impact energy loss   T(v⁻) − T(v⁺) [J] and (T⁻ − T⁺) / T⁻ [1] of each jump with an impulse, T = ½ vᵀH v
//   ankle work in double support  ∫ Σ_{i ankle} τ_i v_i dt over the modes with ≥ 2 feet in contact,
//                        τ = B u + τ_passive (springs, dampers) [J]; ankle_actuator_work: τ = B u only
//   push_off_work        the same over the ankle joints on the chain of the trailing foot of each
//                        double support (the foot in contact whose origin is furthest back, world x, at its start) [J]
//   ankle joints         coordinates whose joint name contains "ankle", or GaitOptions::ankle_joints
// A summary with no event to summarise (no step, no swing, no impact) is NaN.
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "multibody/model.h"
#include "multibody/terrain.h"
#include "trajectory/trajectory.h"

namespace dircon::trajectory {

struct GaitOptions {
  multibody::Terrain terrain = multibody::Terrain::flat();
  int samples_per_segment = 40;          ///< as AuditOptions (≥ 1, ≤ 10000)
  std::vector<std::string> feet;         ///< body names; empty: bodies with ≥ 2 contacts
  std::vector<std::string> ankle_joints; ///< joint names; empty: names containing "ankle"
  int subintervals = 16;                 ///< Simpson pieces per interval of the work integral (even ≥ 2)
  int forward_coordinate = -1;           ///< index into q for advance_per_step (−1: none)
};

struct GaitStep {
  std::string foot, mode;  ///< the landing foot, the mode it lands into
  double t = 0.0;
  double length = 0.0, width = 0.0;  ///< NaN if no other foot is in contact before the jump
};

struct GaitSwing {
  std::string foot;
  double t_start = 0.0, t_end = 0.0;
  double apex_clearance = 0.0, midswing_clearance = 0.0;
};

struct GaitTouchdown {
  std::string contact, mode;
  double t = 0.0;
  double normal_speed = 0.0, tangential_speed = 0.0;
};

struct GaitImpact {
  std::string mode;  ///< the mode the impact leads into
  double t = 0.0;
  double kinetic_before = 0.0, kinetic_after = 0.0;
  double energyLost() const { return kinetic_before - kinetic_after; }
  double fractionLost() const { return kinetic_before > 0.0 ? energyLost() / kinetic_before : 0.0; }
};

struct GaitMetrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double duration = 0.0;
  std::vector<GaitStep> steps;
  std::vector<GaitSwing> swings;
  std::vector<GaitTouchdown> touchdowns;
  std::vector<GaitImpact> impacts;
  double ankle_work_double_support = 0.0;           ///< J (0 without double support)
  double ankle_actuator_work_double_support = 0.0;  ///< J
  double push_off_work = 0.0;                       ///< J, the trailing foot's ankles only
  double double_support_time = 0.0;                 ///< s
  // Summaries (NaN without events):
  double cadence = kNaN, step_length = kNaN, step_width = kNaN, advance_per_step = kNaN;
  double swing_apex_clearance = kNaN, midswing_clearance = kNaN;
  double touchdown_normal_speed = kNaN, touchdown_tangential_speed = kNaN;  ///< max over touchdowns
  double impact_energy_loss = kNaN, impact_energy_fraction = kNaN;          ///< max over impacts
};

/// The feet of `model` (body index -> its contact indices, increasing):
/// the bodies named in `feet`, or, if it is empty, every body carrying ≥ 2
/// contacts. ArgumentError for an unknown body or one without contacts.
std::map<int, std::vector<int>> footBodies(const multibody::Model& model, const std::vector<std::string>& feet);

/// The steps of a contact-mode sequence (gait_metrics.h: a foot touching
/// down): for each jump j (into mode j ≥ 1) the bodies of `feet` without an
/// active contact in mode j − 1 and with one in mode j. `active[j]` are the
/// model contact indices active in mode j.
std::vector<std::pair<int, int>> footTouchdowns(const std::map<int, std::vector<int>>& feet,
                                                const std::vector<std::set<int>>& active);

/// The gait metrics of `plan` (a plan of `model`: Trajectory::checkModel,
/// else ArgumentError). ArgumentError for samples_per_segment outside
/// [1, 10000], odd or < 2 subintervals, a forward_coordinate outside
/// [−1, nq), or a foot or ankle joint name the model does not have.
GaitMetrics gaitMetrics(const multibody::Model& model, const Trajectory& plan, const GaitOptions& options);

/// The summaries as (name, value) pairs in a fixed order, NaN ones left
/// out: cadence, step_length, step_width, advance_per_step, swing_apex_clearance,
/// midswing_clearance, touchdown_normal_speed, touchdown_tangential_speed,
/// impact_energy_loss, impact_energy_fraction, ankle_work_double_support,
/// ankle_actuator_work_double_support, push_off_work, double_support_time.
std::vector<std::pair<std::string, double>> gaitSummary(const GaitMetrics& g);

}  // namespace dircon::trajectory
