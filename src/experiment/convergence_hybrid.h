#pragma once
// Convergence order across an impact (a new result; the paper's Theorem 1
// covers one mode): the hybrid systems of the convergence-order experiment
// (convergence_order.cpp, config key `hybrid_systems`).
//
// A system is a flight (no contact) of fixed duration T₀, then, at the known
// time T₀, an inelastic impact onto `landing_contacts` (eq. 16:
// H(v⁺ − v⁻) = JᵀΛ, J v⁺ = 0, q continuous) and a stance of fixed duration
// T₁ on them (bilateral, held where they touched). x₀ = (q_home + start
// height, v₀) with a seeded random v₀; the input is a seeded random
// first-order hold with input_segments segments per mode (so T₀ is a knot).
//
// The known impact time fixes where the contacts are at T₀, which the
// forward prediction must reproduce: the flight is translation invariant,
// so the start height (base_z of x₀) is left free in the NLP and the guard
// φ_n(q(T₀)) = 0 at the jump determines it, while the reference finds it
// from one IDA run (the foot's height at T₀ from q_home, subtracted).
//
// Reference: IDA (ida_reference.h) over the flight; the impact map solved at
// x⁻(T₀) (multibody::impactMap); IDA over the stance from (q⁻, v⁺). Its
// error is bounded by tolerance refinement (rtol vs check_rtol) per phase.
// Each transcription predicts both modes with N segments each (fixed h₀ =
// T₀/N, h₁ = T₁/N), the inputs fixed at every knot, and its max state error
// over the knots before the impact (t ∈ [0, T₀], x⁻ included) and after
// (t ∈ [T₀, T₀ + T₁], x⁺ included) and its impulse error are fitted
// separately.
#include <memory>
#include <string>
#include <vector>

#include "transcription/forward_prediction.h"
#include "experiment/config.h"
#include "experiment/registry.h"
#include "reference/ida_reference.h"

namespace dircon::experiment {

/// What the hybrid systems share with the single-mode sweep.
struct HybridSweep {
  std::vector<transcription::Method> methods;
  std::vector<int> Ns;  ///< segments per mode
  int input_segments = 8;  ///< per mode
  reference::IdaOptions ida, ida_check;
  double floor_factor = 10.0;
  transcription::ForwardPredictionOptions fpo;
  bool accept_acceptable = true;
};

/// One entry of `hybrid_systems`, built and checked before any solve.
struct HybridSystem {
  std::string name, model_file, landing;
  multibody::Model model;
  multibody::ConstraintSet flight_set, stance_set;
  double T0 = 0.0, T1 = 0.0;
  int height_index = -1;  ///< the free start-height coordinate of x0
  double input_amplitude = 0.0, velocity_scale = 0.0;
  Eigen::VectorXd x0;     ///< with the reference's start height (drawn by startHybridSystems)
  std::unique_ptr<reference::FirstOrderHold> flight_input, stance_input;
};

/// The `hybrid_systems` key of the experiment's schema (optional).
ParamSpec hybridSystemsParam();
/// The table `convergence_hybrid`: one row per hybrid system, method and N.
TableSpec hybridTable();

/// Reads and checks every entry of `hybrid_systems` (none if the key is
/// absent), computing nothing: InputError naming the key for a bad entry.
std::vector<HybridSystem> readHybridSystems(const Config& cfg, const HybridSweep& sweep);
/// Draws each system's x0 and inputs from its own stream (seeded from the
/// run's seed and its name) and finds its start height (one IDA run).
void startHybridSystems(std::vector<HybridSystem>& systems, RunContext& ctx, const HybridSweep& sweep);

/// Runs them: rows of convergence_hybrid, metrics "<system>.<method>.order_before_impact",
/// "...order_after_impact", "...impulse_order", ..., and DIRCON's plan at the
/// first N of the sweep (the coarsest, a small file) as the trajectory file
/// <system>.dircon.N<N>.trajectory.json.
void runHybridSystems(const std::vector<HybridSystem>& systems, RunContext& ctx, const HybridSweep& sweep);

/// A solve that counts as a result: Ipopt succeeded, or (if accepted) stopped
/// at its acceptable level while feasible to 10 constr_viol_tol (the defect
/// rows are O(x/h), so round-off alone reaches ~1e-12 |x|/h).
bool acceptedSolve(const nlp::SolveResult& solve, const transcription::ForwardPredictionOptions& fpo,
                   bool accept_acceptable);

}  // namespace dircon::experiment
