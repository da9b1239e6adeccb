#pragma once
// Rigid unilateral contact with Coulomb friction for the hybrid simulator:
// contact modes, the inelastic impact map and the choice of the active set.
//
// A contact point C of the model is in one of three states (ContactMode):
//   off    gap g = p_z - h(p_x, p_y) ≥ 0 (multibody::Terrain), no force;
//   stick  the point is held (all pointDim rows of φ), force λ_C with
//          λ_n ≥ 0 and ‖λ_t‖ ≤ μ λ_n (the exact Coulomb cone);
//   slide  only the normal row is held, the tangential force is on the cone
//          boundary opposing the slip: λ_t = -μ λ_n e (e the unit slip
//          direction of the point's tangential velocity).
// The terrain normal is world +z (terrain.h), so "normal" is the world-z row
// of the contact and "tangential" the other constraint axes (x for planar
// models, x and y for spatial ones).
//
// Impact (touchdown, or a disturbance impulse p on a body). With v⁻ the
// velocity before and the candidate contacts those touching the terrain
// (|g| ≤ gap_tolerance), choose for each candidate stick / slide / off and
// solve the inelastic impact of the held rows:
//   H (v⁺ - v⁻) = J_pᵀ p + Wᵀ Λ,   G v⁺ = 0,
// with G, W the held rows and force rows of the choice (ida_stepper.h): a
// choice without sliding (G = W = J, plastic) is the impact map of eq. (16),
// multibody::impactMap; one with sliding contacts integration::solveHeld. The
// choice is the first (stick before slide before off, contact by contact in
// the model's order) that satisfies the complementarity conditions:
//   stick: Λ_n ≥ 0, ‖Λ_t‖ ≤ μ Λ_n;
//   slide: Λ_n ≥ 0, Λ_t = -μ Λ_n e and v⁺_t · e ≥ 0 (e: planar ±x; spatial:
//          the pre-impact slip direction as the first guess, then iterated
//          to the post-impact slip, e ← v⁺_t / ‖v⁺_t‖, until it is a fixed
//          point (≤ 100 iterations): the impulse opposes the slip it leaves);
//   off:   v⁺_n ≥ 0 (Λ = 0).
// Loops are always held. So an impact never pulls, every impulse is inside
// the friction cone and no touching point ends up penetrating.
//
// Continuous mode (after an impact, at a root, at the start). The candidates
// are the touching points that are not separating (v_n ≤ velocity_tolerance).
// A candidate moving tangentially (|v_t| > velocity_tolerance) may slide
// along its slip or leave; one at rest may stick, start sliding (planar ±x;
// spatial: against the sticking tangential force) or leave. The chosen mode
// is the first consistent with the constrained accelerations and forces of
// integration::modeDynamics:
//   stick: λ_n ≥ 0, ‖λ_t‖ ≤ μ λ_n;  slide: λ_n ≥ 0, and from rest a_t · e ≥ 0;
//   off:   a_n ≥ 0 (the point does not accelerate into the terrain).
// At a root the triggering contact's old state is tried last (else the
// root's own marginal case would keep the mode and let a contact pull); at a
// controller sample and after an impact the current state is tried first.
// Tolerances: forces and impulses are compared with force_tolerance times
// the weight scale m_total·max(|g|, 1) (per second for impulses),
// velocities with velocity_tolerance and accelerations with
// acceleration_tolerance.
//
// Redundant sets (rank-deficient G, e.g. toe and heel of a planar foot, the
// four corners of a flat box): forces and impulses are the least-norm ones
// if those are admissible, else the least-norm distribution with the same
// net generalized force inside the (polygonal, inscribed) cones
// (force_distribution.h, src/sim/README.md).
// Limitations: the spatial sliding directions of the continuous mode are
// single guesses (against the sticking force), those of an impact a
// fixed-point iteration that may not converge, so a spatial impact or
// mode may find no consistent choice and is then reported (kNoConsistent*),
// not invented; enumeration is up to 4^k (planar: stick, slide ±x, off) over the k
// touching contacts (fine for the few points of these robots; refused above
// kMaxCandidates).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "integration/ida_stepper.h"
#include "multibody/data.h"
#include "multibody/model.h"
#include "multibody/terrain.h"

namespace dircon::sim {

enum class ContactState { kOff, kStick, kSlide };
const char* toString(ContactState state);

struct ContactMode {
  ContactState state = ContactState::kOff;
  Eigen::Vector3d slip_W = Eigen::Vector3d::Zero();  ///< kSlide: unit tangential slip direction
};
/// One entry per model contact (Model::contacts order).
using Mode = std::vector<ContactMode>;
/// "left_toe:stick right_toe:off …".
std::string describe(const multibody::Model& model, const Mode& mode);

/// Largest number of touching contacts the enumerations accept.
constexpr int kMaxCandidates = 8;

struct ContactOptions {
  multibody::Terrain terrain = multibody::Terrain::flat();
  double mu = 1.0;                       ///< Coulomb friction coefficient (≥ 0)
  double gap_tolerance = 1e-7;           ///< m, |g| below this counts as touching
  double velocity_tolerance = 1e-7;      ///< m/s
  double acceleration_tolerance = 1e-7;  ///< m/s²
  double force_tolerance = 1e-9;         ///< relative to the weight scale
};
/// Throws ArgumentError "<where>: argument 'contact': …" on invalid options.
void checkContactOptions(const char* where, const ContactOptions& options);

/// The stepper mode (constraint set of the held contacts with the model's
/// loops, sliding laws t_W = -μ e) of a contact mode.
integration::StepperMode stepperMode(const multibody::Model& model, const Mode& mode, double mu);

/// Per-contact kinematics at (q, v): gap, world position and velocity.
struct PointState {
  double gap = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
};
std::vector<PointState> pointStates(const multibody::Model& model, multibody::Data<double>& data,
                                    const ContactOptions& options, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& v);

/// Tangential part of a world vector (its components along the model's
/// non-z constraint axes; the rest zero).
Eigen::Vector3d tangential(const multibody::Model& model, const Eigen::Vector3d& a_W);

/// Forces of every contact (world vectors, zero when off) from the set's λ
/// of a mode.
std::vector<Eigen::Vector3d> contactForces(const multibody::Model& model, const Mode& mode,
                                           const Eigen::VectorXd& lambda);

/// Forces of every contact of a mode from integration::modeDynamics's λ at the
/// configuration in `data`, the redundant part chosen by admissibleForces
/// (force_distribution.h) with the tolerance force_tolerance × m g.
std::vector<Eigen::Vector3d> modeContactForces(const multibody::Model& model, multibody::Data<double>& data,
                                               const ContactOptions& options, const Mode& mode,
                                               const Eigen::VectorXd& lambda);

/// Result of an impact: v⁺, the contacts' impulses (world, zero if off) and
/// the chosen impact mode (off / stick / slide per contact).
struct ImpactResult {
  bool ok = false;
  std::string message;  ///< why no consistent choice exists
  Eigen::VectorXd v_plus;
  std::vector<Eigen::Vector3d> impulse_W;
  Mode mode;
};
/// Solves the impact at configuration q with pre-impact velocity v_minus and
/// the external generalized impulse tau_ext (nv; zero for a plain touchdown).
ImpactResult solveImpact(const multibody::Model& model, multibody::Data<double>& data, const ContactOptions& options,
                         const Eigen::VectorXd& q, const Eigen::VectorXd& v_minus, const Eigen::VectorXd& tau_ext);

/// Result of the continuous mode choice.
struct ModeChoice {
  bool ok = false;
  std::string message;
  Mode mode;
};
/// Chooses the contact mode at (q, v) under input u (see the file comment).
/// `trigger` (or -1) is the contact whose root fired; its state in `current`
/// is tried last for it. With prefer_current, every other candidate tries its
/// state in `current` first (so a consistent current mode is kept, e.g. at a
/// controller sample or after an impact).
ModeChoice chooseMode(const multibody::Model& model, multibody::Data<double>& data, const ContactOptions& options,
                      const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u,
                      const Mode& current, int trigger = -1, bool prefer_current = false);

}  // namespace dircon::sim
