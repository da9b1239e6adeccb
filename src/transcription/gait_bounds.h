#pragma once
// Gait-quality bounds (issue 18, "Gait quality, measured"; the measures are
// trajectory/gait_metrics.h): the usual remedies for a shuffling gait that
// lands hard, as constraints of the transcription.
//   TouchdownVelocity  at the pre-impact knot (the last knot of the mode
//                      before a jump that adds contacts), per landing
//                      contact C with ṗ_C = J_C(q) v⁻: the normal velocity
//                      n·ṗ_C [m/s] and the squared tangential speed
//                      |ṗ_C − (n·ṗ_C) n|² [m²/s²] (n = +z, multibody/terrain.h).
//                      Bounds: −b_n ≤ n·ṗ_C ≤ b_n, |ṗ_t|² ≤ b_t².
//   StepLength         at the same knot, for a foot that touches down
//                      (gait_metrics.h: a step): the forward (world x)
//                      distance of its body origin ahead of the mean of the
//                      other feet in contact before the jump [m], in [min, max].
// Both local variables x = (q, v) of that knot (2n); exact Jacobians by AD.
// Cadence bounds need no term of their own: with the steps of the mode
// sequence fixed, 60 · steps / duration ∈ [c_min, c_max] is the duration
// term (Transcription::addDurationBound) with [60 steps / c_max, 60 steps / c_min].
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nlp/term.h"
#include "transcription/transcription.h"
#include "transcription/workspace.h"
#include "multibody/kinematics.h"

namespace dircon::transcription {

/// Rows (n·ṗ_C, |ṗ_C,t|²) per listed contact at x = (q, v).
class TouchdownVelocity : public nlp::AutoDiffTerm<TouchdownVelocity> {
 public:
  TouchdownVelocity(const multibody::Model& model, std::vector<int> contacts)
      : model_(model), contacts_(std::move(contacts)), ws_(model) {}
  std::string name() const override { return "touchdown_velocity"; }
  int rows() const override { return 2 * static_cast<int>(contacts_.size()); }
  int vars() const override { return 2 * model_.nq(); }
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const int n = model_.nq();
    auto& data = ws_.get<S>();
    multibody::forwardKinematics(model_, data, z.head(n));
    out.resize(rows());
    multibody::Mat3X<S> J_WC;
    for (size_t i = 0; i < contacts_.size(); ++i) {
      multibody::pointJacobian(model_, data, model_.contacts[contacts_[i]], J_WC);
      const multibody::Vec3<S> pdot = J_WC * z.tail(n);
      out(2 * i) = pdot(2);
      out(2 * i + 1) = pdot(0) * pdot(0) + pdot(1) * pdot(1);
    }
  }

 private:
  const multibody::Model& model_;
  std::vector<int> contacts_;
  Workspace ws_;
};

/// One row: x of body `foot`'s origin minus the mean x of the `stance` bodies' origins, at q.
class StepLength : public nlp::AutoDiffTerm<StepLength> {
 public:
  StepLength(const multibody::Model& model, int foot, std::vector<int> stance)
      : model_(model), foot_(foot), stance_(std::move(stance)), ws_(model) {}
  std::string name() const override { return "step_length"; }
  int rows() const override { return 1; }
  int vars() const override { return 2 * model_.nq(); }
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    auto& data = ws_.get<S>();
    multibody::forwardKinematics(model_, data, z.head(model_.nq()));
    S stance(0.0);
    for (int b : stance_) stance += data.p_WB[b](0);
    out.resize(1);
    out(0) = data.p_WB[foot_](0) - stance / static_cast<double>(stance_.size());
  }

 private:
  const multibody::Model& model_;
  int foot_;
  std::vector<int> stance_;
  Workspace ws_;
};

/// The bounds of `gait_bounds:` (experiments/README.md); absent: none.
struct GaitBounds {
  std::optional<double> touchdown_normal_speed;      ///< b_n [m/s], > 0
  std::optional<double> touchdown_tangential_speed;  ///< b_t [m/s], > 0
  std::optional<std::pair<double, double>> step_length;  ///< [m]
  std::optional<std::pair<double, double>> cadence;      ///< [steps/min], 0 < min ≤ max
  std::vector<std::string> feet;  ///< foot bodies (trajectory::footBodies); empty: bodies with ≥ 2 contacts
  bool empty() const { return !touchdown_normal_speed && !touchdown_tangential_speed && !step_length && !cadence; }
};

/// The steps of the transcription's mode sequence (trajectory::footTouchdowns).
int countSteps(const Transcription& tr, const std::vector<std::string>& feet);

/// Adds the bounds to `tr`'s problem: the touchdown velocity at every jump
/// that adds contacts, the step length at every step with another foot in
/// contact, the cadence as a duration bound. ArgumentError for a bound ≤ 0,
/// NaN or min > max, a step-length or cadence bound on a sequence without a
/// step (naming the bound), or an unknown foot.
void addGaitBounds(Transcription& tr, const GaitBounds& bounds);

}  // namespace dircon::transcription
