#pragma once
// The `audit:` and `guards:` keys of the trajectory-optimisation config
// (experiments/README.md), kept apart from trajectory_config.cpp:
//
//   audit:                     the dense between-knot audit of every solved
//     enforce: true            plan (trajectory/audit.h); a violation beyond
//     samples_per_segment: 40  its tolerance makes the sub-run a failure
//     tolerances: {penetration: 1e-3, joint_limits: 1e-3,     ("audit_failed:
//                  coordinate_bounds: 1e-3, velocity_limits: 0.01, <check>")
//                  friction: 1.0, stance_drift: 0.01}
//   guards:                    NLP constraints between the knots
//     collocation_points: true TranscriptionOptions::collocation_guards
//     velocity_limits: true    TranscriptionOptions::velocity_limits
// Every key is optional; the defaults are the values shown.
#include "transcription/transcription.h"
#include "experiment/config.h"
#include "trajectory/audit.h"

namespace dircon::experiment {

struct AuditConfig {
  bool enforce = true;  ///< a failed check fails the sub-run
  int samples_per_segment = 40;
  trajectory::AuditTolerances tolerances;
};

/// The schema entries of `audit` and `guards`.
ParamSpec auditParamSpec();
ParamSpec guardsParamSpec();

/// `audit:` of `cfg` (defaults if absent); InputError naming the key.
AuditConfig parseAuditConfig(const Config& cfg);
/// `guards:` of `cfg` into `options` (untouched where absent).
void parseGuards(const Config& cfg, transcription::TranscriptionOptions& options);

}  // namespace dircon::experiment
