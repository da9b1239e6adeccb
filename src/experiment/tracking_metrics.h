#pragma once
// What a closed-loop run of a periodic gait measures (issue 19, paper Fig. 5
// and §IV-A): the tracking error per step and around every planned impact,
// and the executed cost of transport beside the nominal one. The error is
// x̃(t) = x(t) − x₀(t) at every control sample against the gait's nominal at
// the same time (MirroredGait::nominalState), over the `tracked`
// coordinates (e.g. body pitch and the joints: the base translations follow
// where the feet landed) and their velocities.
#include <vector>

#include "experiment/mirrored_gait.h"
#include "sim/simulator.h"

namespace dircon::experiment {

struct StepError {
  double q_max = 0.0, q_rms = 0.0;  ///< over the samples of the step and the tracked coordinates [rad|m]
  double v_max = 0.0, v_rms = 0.0;  ///< their velocities [rad/s|m/s]
  int samples = 0;
};

struct ImpactError {
  int step = 0;
  double t_planned = 0.0;
  double touchdown = -1.0;   ///< the simulator's first touchdown within ±window of it (-1: none)
  double q_before = 0.0;     ///< max ‖q̃‖∞ over [t − window, t)
  double q_after = 0.0;      ///< max ‖q̃‖∞ over [t, t + window]
  double q_step_end = 0.0;   ///< max ‖q̃‖∞ over the last window of the following step span [t + T − window, t + T)
  bool recovered = false;    ///< q_step_end ≤ q_before·(1 + 1e-9) + floor: back below the pre-impact level within a step
};

struct TrackingMetrics {
  std::vector<StepError> steps;       ///< one per gait step reached
  std::vector<ImpactError> impacts;   ///< planned impacts the run reached (with their full after-window)
  double executed_work = 0.0;         ///< ∫ Σ|u_i q̇_a,i| dt [J]
  double executed_distance = 0.0;     ///< forward displacement [m]
  double executed_cot = 0.0;          ///< executed_work / (M g d); 0 if d ≤ 1e-3 m
  double nominal_cot = 0.0;           ///< of the plan (trajectory::costOfTransport; every step alike)
  double simulated_time = 0.0;
};

/// `tracked`: coordinate indices; `window` [s] around impacts; `recovery_floor`
/// [rad|m] below which an error counts as recovered whatever its level before.
TrackingMetrics trackingMetrics(const multibody::Model& model, const MirroredGait& gait, const sim::SimResult& run,
                                const std::vector<int>& tracked, double window = 0.05, double recovery_floor = 1e-3);

}  // namespace dircon::experiment
