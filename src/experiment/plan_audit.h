#pragma once
// The between-knot audit (trajectory/audit.h) in the trajectory-optimisation
// experiment: its options from a parsed config, its JSON form (a sub-run's
// result travels from its worker as JSON), the `audit` table's rows, and
// `dircon audit`, which audits a stored trajectory file without re-solving.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/cli.h"
#include "experiment/run_context.h"
#include "experiment/trajectory_config.h"
#include "trajectory/audit.h"

namespace dircon::experiment {

/// The terrain, coordinate_bounds, per-mode friction coefficients and the
/// `audit:` settings of `p`.
trajectory::AuditOptions auditOptions(const TrajectoryProblem& p);

/// "audit_failed:<check>" for the first failed check; "" if all pass.
std::string auditStatus(const trajectory::PlanAudit& audit);

nlohmann::json toJson(const trajectory::PlanAudit& audit);
trajectory::PlanAudit planAuditFromJson(const nlohmann::json& j);

/// The `audit` table's schema, and one row per check of one plan.
TableSpec auditTableSpec();
void addAuditRows(Table& table, const std::string& method, int seed_index, const trajectory::PlanAudit& audit);

/// One line per check: value, tolerance, verdict, where.
std::string auditText(const trajectory::PlanAudit& audit);

/// `dircon audit`: the plan of `r.trajectory` for the robot named in it (or
/// the config's), audited with the config's terrain, bounds and friction
/// (without one: flat ground at z = 0, the model's limits, no friction
/// cones). Returns 0 if every check passes, 1 otherwise.
int auditCommand(const AuditRequest& r, std::ostream& out);

}  // namespace dircon::experiment
