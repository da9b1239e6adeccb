#pragma once
// A periodic gait of several steps from one planned step (issue 19): step k
// (k = 0, 1, ...) is the plan mirrored k times (multibody/mirror.h, the
// model's left/right map M) and moved forward by k step lengths d along the
// forward coordinate, over [t0 + kT, t0 + (k + 1)T]. Because M is a symmetry
// of the robot, a controller built on the one planned step serves every
// step: the measured state is taken into the plan's frame,
//   x_plan = M^k (x − k d e_fwd),   t_plan = t − kT,
// the plan's controller evaluated there, and its input taken back with the
// input map M_u (the actuators of mirrored coordinates swap): u = M_u^k u_plan.
// The nominal of the whole gait is x₀(t) = M^k x_plan,0(t − kT) + k d e_fwd.
#include <Eigen/Core>

#include "multibody/mirror.h"
#include "multibody/model.h"
#include "trajectory/trajectory.h"

namespace dircon::experiment {

class MirroredGait {
 public:
  /// Keeps references to model and plan. Throws ArgumentError naming the
  /// argument for steps < 1, a model without a mirror map, an unknown
  /// forward coordinate, a plan of another robot, a mirror map whose swapped
  /// coordinates are not driven by actuators alike (no input map), and a
  /// plan that is not periodic under M to `periodicity_tolerance` (its start
  /// state against the mirrored end, the forward position left out).
  MirroredGait(const multibody::Model& model, const trajectory::Trajectory& plan, int steps,
               const std::string& forward_coordinate, double periodicity_tolerance = 1e-6);

  int steps() const { return steps_; }
  double startTime() const { return t0_; }
  double stepDuration() const { return T_; }
  double endTime() const { return t0_ + steps_ * T_; }
  double stepLength() const { return d_; }
  int forwardIndex() const { return fwd_; }
  /// max |x_plan(start) − M x_plan(end)| without the forward position.
  double periodicityError() const { return periodicity_error_; }

  /// The step whose span holds t (the later one at a boundary; clamped to [0, steps − 1]).
  int stepAt(double t) const;
  double planTime(double t, int k) const { return t - k * T_; }
  /// M^k (x − k d e_fwd) (2 nq).
  Eigen::VectorXd toPlanFrame(const Eigen::VectorXd& x, int k) const;
  /// M_u^k u (nu).
  Eigen::VectorXd inputFromPlanFrame(const Eigen::VectorXd& u_plan, int k) const;
  /// The gait's nominal state and input at t (step stepAt(t)).
  Eigen::VectorXd nominalState(double t) const;
  Eigen::VectorXd nominalInput(double t) const;
  const trajectory::Trajectory& plan() const { return plan_; }

 private:
  Eigen::VectorXd mirrorState(const Eigen::VectorXd& x, int k) const;

  const multibody::Model& model_;
  const trajectory::Trajectory& plan_;
  multibody::MirrorMap mirror_;
  std::vector<int> input_perm_;  ///< (M_u u)_i = input_sign_i u_input_perm_i
  Eigen::VectorXd input_sign_;
  int steps_ = 1, fwd_ = 0;
  double t0_ = 0.0, T_ = 0.0, d_ = 0.0, periodicity_error_ = 0.0;
};

}  // namespace dircon::experiment
