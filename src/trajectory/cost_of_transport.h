#pragma once
// The mechanical cost of transport of a plan (issue 6; the paper's "total
// joint work", §IV): the absolute work of the actuators over the distance
// travelled times the weight,
//
//   COT = (1 / (M g d)) ∫ Σ_i |u_i(t) q̇_a,i(t)| dt,   q̇_a = Bᵀ v
//
// over every mode of the plan, u_i the input of actuator i, q̇_a,i the
// velocity of the coordinate it drives (B, nv x nu, the model's actuation
// selection), M the model's total mass, g = |gravity|, d the displacement of
// the forward coordinate from the plan's start to its end. Dimensionless.
// Used by the trajectory-optimisation experiment and the control work.
#include "multibody/model.h"
#include "trajectory/trajectory.h"

namespace dircon::trajectory {

/// ∫ Σ_i |u_i (Bᵀv)_i| dt [J] over the whole plan: composite Simpson on
/// `subintervals` (even, >= 2) pieces of every interval between consecutive
/// breakpoints of the state spline and the input hold, so the integrand is
/// smooth on each piece except where a power changes sign (error O(h²)
/// there, h = interval / subintervals). Throws ArgumentError if the plan is
/// not one of `model` (Trajectory::checkModel) or subintervals is odd or < 2.
double absoluteActuatorWork(const Trajectory& plan, const multibody::Model& model, int subintervals = 64);

/// q_c(end) − q_c(start) [m] of coordinate index `forward_index` (its
/// last mode's end state minus its first mode's start state). Throws
/// ArgumentError for an index outside [0, nq).
double distanceTravelled(const Trajectory& plan, int forward_index);

/// COT = absoluteActuatorWork / (M g |d|), d = distanceTravelled. Throws
/// ArgumentError if |d| < min_distance (COT is then meaningless) or as above.
double costOfTransport(const Trajectory& plan, const multibody::Model& model, int forward_index,
                       double min_distance = 1e-3, int subintervals = 64);

}  // namespace dircon::trajectory
