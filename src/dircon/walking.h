#pragma once
// The planar walking cycle of paper §IV-A as plain transcription values, so
// that tests and the benchmark build the same problem (the experiment
// experiments/planar_biped_walk.yaml uses a finer mesh, 31 single-support
// knots and double-support h <= 0.04 s, which the between-knots manifold
// check needs: results/README.md, "Planar walking"):
//
//   double support (both feet flat, left ahead)  -> left single support
//   (right foot swings, released without impulse) -> double support again
//   (right heel and toe strike: impact, eq. 16)
//
// periodic with the robot's mirror map (x_0 = M x_end up to the forward
// translation, periodic.h: the right foot that lands ahead becomes the left
// foot ahead of the next step), a minimum average forward speed, swing-foot
// clearance at mid-swing, every mode seeded at the home pose. Cost: effort
// h Σ uᵀu (weight 1, Simpson) plus the paper's smoothing term
// w Σ ‖f̄(x_k, u_k, λ_k)‖² (w = 1e-4).
#include <memory>
#include <string>
#include <vector>

#include "dircon/ipopt_solver.h"
#include "dircon/transcription.h"

namespace dircon::transcription {

/// Defaults: the parameters measured to converge (results/README.md, "Planar walking").
struct PlanarWalkSpec {
  int double_support_knots = 3;
  int single_support_knots = 11;
  /// Bounds on each mode's time step; a double-support phase lasts at least
  /// (K − 1) h_min (the lower bound keeps it from collapsing to an instant).
  double double_support_h = 0.03, double_support_h_min = 0.02, double_support_h_max = 0.1;
  double single_support_h = 0.05, single_support_h_min = 0.02, single_support_h_max = 0.15;
  double min_average_speed = 0.3;  ///< [m/s] over the cycle, coordinate base_x
  double clearance = 0.03;         ///< [m] swing toe and heel at mid-swing
  double mu = 1.0;                 ///< friction coefficient of every contact
  FrictionModel friction = FrictionModel::kPolyhedral;  ///< in the plane the 2-facet polyhedron is the exact cone
  double effort_weight = 1.0;
  double acceleration_weight = 1e-4;
};

/// The three modes (names "double", "left_stance", "double_again") of a
/// planar biped with contacts left_toe, left_heel, right_toe, right_heel.
std::vector<ModeSpec> planarWalkModes(const multibody::Model& model, const PlanarWalkSpec& spec);

/// The whole problem: modes, periodicity with model.mirror (ArgumentError
/// if the model file declares none), speed bound on base_x, costs.
std::unique_ptr<Transcription> planarWalkTranscription(const multibody::Model& model, const PlanarWalkSpec& spec,
                                                       const TranscriptionOptions& options = {});

/// Ipopt settings for a walking cycle (L-BFGS, single-threaded MUMPS):
///  - bound_relax_factor 0: the double-support time steps end at their lower
///    bound h_min, and Ipopt relaxes a bound by 1e-8 absolute while it
///    iterates; projecting h back onto h_min at the end moves the defect
///    by ∂ḡ/∂h · 1e-8 with ∂ẋ_s/∂h = −3/(2h²)(x_{k+1} − x_k) ~ 1e4, i.e. a
///    reported violation of 3e-5 to 2e-4 after Ipopt's own 1e-11 (the
///    "stall" diagnosed in the README before this fix);
///  - tol 1e-6: L-BFGS's scaled dual infeasibility levels off at 1e-7 to
///    1e-6 on costs of 1e2–1e3 (relative 1e-9), and with 1e-8 most seeds end
///    "acceptable" after 15 more iterations; constr_viol_tol stays 1e-8.
IpoptOptions walkingIpoptOptions();

}  // namespace dircon::transcription
