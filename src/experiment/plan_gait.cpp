#include "experiment/plan_gait.h"

#include <sstream>

namespace dircon::experiment {
namespace tj = trajectory;

tj::GaitOptions gaitOptions(const TrajectoryProblem& p) {
  tj::GaitOptions o;
  o.terrain = p.options.terrain;
  o.samples_per_segment = p.audit.samples_per_segment;
  o.feet = p.gait.feet;
  o.ankle_joints = p.gait.ankle_joints;
  o.forward_coordinate = p.forward_index;
  return o;
}

std::string gaitText(const tj::GaitMetrics& g) {
  std::ostringstream os;
  os.precision(4);
  for (const auto& [name, value] : tj::gaitSummary(g)) os << "  " << name << " = " << value << "\n";
  for (const auto& s : g.steps)
    os << "  step: " << s.foot << " into " << s.mode << " at t = " << s.t << " s, length " << s.length << " m, width "
       << s.width << " m\n";
  for (const auto& s : g.swings)
    os << "  swing: " << s.foot << " over [" << s.t_start << ", " << s.t_end << "] s, apex clearance "
       << s.apex_clearance << " m, mid-swing " << s.midswing_clearance << " m\n";
  for (const auto& d : g.touchdowns)
    os << "  touchdown: " << d.contact << " into " << d.mode << " at t = " << d.t << " s, normal " << d.normal_speed
       << " m/s, tangential " << d.tangential_speed << " m/s\n";
  for (const auto& i : g.impacts)
    os << "  impact into " << i.mode << " at t = " << i.t << " s: kinetic energy " << i.kinetic_before << " -> "
       << i.kinetic_after << " J, lost " << i.energyLost() << " J (" << 100.0 * i.fractionLost() << " %)\n";
  return os.str();
}

void recordGait(RunContext& ctx, const std::string& key, const TrajectoryProblem& p, const tj::Trajectory& plan) {
  const tj::GaitMetrics g = tj::gaitMetrics(p.model, plan, gaitOptions(p));
  for (const auto& [name, value] : tj::gaitSummary(g)) ctx.metric(key + ".best.gait." + name, value);
  ctx.log() << key << ": gait of the best plan (trajectory/gait_metrics.h)\n" << gaitText(g);
}

}  // namespace dircon::experiment
