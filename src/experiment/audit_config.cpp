#include "experiment/audit_config.h"

namespace dircon::experiment {
namespace tj = trajectory;


ParamSpec auditParamSpec() {
  std::vector<ParamSpec> tolerances;
  for (tj::AuditCheck c : tj::kAuditChecks)
    tolerances.push_back(ParamSpec(tj::toString(c), ParamType::kDouble, "[" + tj::auditUnit(c) + "]").nonNegative().optional());
  return ParamSpec("audit", ParamType::kMap, "dense between-knot audit of each solved plan (trajectory/audit.h)")
      .optional()
      .withFields({ParamSpec("enforce", ParamType::kBool, "a violation beyond its tolerance fails the sub-run (default true)")
                       .optional(),
                   ParamSpec("samples_per_segment", ParamType::kInt, "evenly spaced intervals per knot segment (default 40)")
                       .positive()
                       .optional(),
                   ParamSpec("tolerances", ParamType::kMap, "per check (defaults: trajectory/audit.h)")
                       .optional()
                       .withFields(tolerances)});
}

ParamSpec guardsParamSpec() {
  return ParamSpec("guards", ParamType::kMap, "constraints between the knots (default all true)")
      .optional()
      .withFields({ParamSpec("collocation_points", ParamType::kBool,
                             "joint limits, speed limits and terrain gaps of swing contacts at the collocation points")
                       .optional(),
                   ParamSpec("velocity_limits", ParamType::kBool, "|v| <= the URDF velocity limits (knots, collocation points)")
                       .optional()});
}

AuditConfig parseAuditConfig(const Config& cfg) {
  AuditConfig a;
  if (!cfg.has("audit")) return a;
  const Config c = cfg.child("audit");
  if (c.has("enforce")) a.enforce = c.getBool("enforce");
  if (c.has("samples_per_segment")) {
    a.samples_per_segment = c.getInt("samples_per_segment", Sign::kPositive);
    if (a.samples_per_segment > 10000) c.invalid("samples_per_segment", "", "at most 10000");
  }
  if (!c.has("tolerances")) return a;
  const Config t = c.child("tolerances");
  for (tj::AuditCheck check : tj::kAuditChecks)
    if (t.has(tj::toString(check))) a.tolerances.at(check) = t.getDouble(tj::toString(check), Sign::kNonNegative);
  return a;
}

void parseGuards(const Config& cfg, transcription::TranscriptionOptions& options) {
  if (!cfg.has("guards")) return;
  const Config g = cfg.child("guards");
  if (g.has("collocation_points")) options.collocation_guards = g.getBool("collocation_points");
  if (g.has("velocity_limits")) options.velocity_limits = g.getBool("velocity_limits");
}

}  // namespace dircon::experiment
