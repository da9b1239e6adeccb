#pragma once
// A plan: the state, input and contact forces of a (hybrid) trajectory as
// functions of time, for every consumer below and beside the transcription
// (the IDA reference replay, the figures, the equality-constrained LQR).
//
// A trajectory is a list of modes, each a contact set held over [t_start,
// t_end], consecutive in time (t_end of mode j = t_start of mode j + 1). At a
// mode boundary the state may jump (an impact: q continuous, v⁺ = v⁻ +
// H⁻¹JᵀΛ, paper eqs. 15–16); each mode has its own state spline, so the
// pre- and post-impact states are both kept.
//
// Per mode, with n = nq = nv, m = nu, d = constraint rows of the mode's set:
//   state  x(t) = (q, v) (2n), cubic Hermite through the knots and, for the
//          Hermite–Simpson transcriptions, the collocation points, with slopes
//          ẋ = (v, f̄(x, u, λ)) (eq. 2) at the knots (cubic_hermite.h);
//   input  u(t) (m), first-order hold between the knots;
//   force  λ(t) (d), linear between its samples: λ_k at the knots and the
//          transcription's collocation-point force (DIRCON's λ̄, eq. 8) at
//          the collocation points, where the method has them.
#include <string>
#include <vector>

#include "multibody/model.h"
#include "trajectory/cubic_hermite.h"
#include "trajectory/first_order_hold.h"

namespace dircon::trajectory {

struct Mode {
  std::string name;
  std::vector<std::string> contacts;  ///< active contacts (the model's loops are always active)
  CubicHermiteSpline state;           ///< x = (q, v), 2n
  FirstOrderHold input;               ///< u, m
  FirstOrderHold force;               ///< λ, d
  Eigen::VectorXd knot_times;         ///< the transcription's knots, strictly increasing (a subset of state.times())
  /// Λ of the impact into this mode (eq. 16: H(v⁺ − v⁻) = JᵀΛ at its start),
  /// d rows of this mode's set; empty if the mode starts without one (mode
  /// 0, or a change that only releases contacts).
  Eigen::VectorXd impulse = Eigen::VectorXd();

  double startTime() const { return state.startTime(); }
  double endTime() const { return state.endTime(); }
};

class Trajectory {
 public:
  /// Throws ArgumentError naming the mode and the argument for an empty mode
  /// list, a state of size other than 2·nq, an input of size other than nu,
  /// an input or force span other than the state's, knot times that are not
  /// breakpoints of the state, or modes that are not consecutive in time
  /// (relative gap > 1e-12), or a non-finite impulse.
  Trajectory(std::string robot, int nq, int nu, std::vector<Mode> modes);

  const std::string& robot() const { return robot_; }
  int nq() const { return nq_; }
  int nu() const { return nu_; }
  int numModes() const { return static_cast<int>(modes_.size()); }
  const Mode& mode(int j) const;
  const std::vector<Mode>& modes() const { return modes_; }
  double startTime() const { return modes_.front().startTime(); }
  double endTime() const { return modes_.back().endTime(); }

  /// The mode whose span contains t; at a boundary the later mode (the
  /// post-impact state). Throws ArgumentError for t outside the plan.
  int modeAt(double t) const;
  Eigen::VectorXd state(double t) const { return mode(modeAt(t)).state.value(t); }
  Eigen::VectorXd input(double t) const { return mode(modeAt(t)).input.value(t); }

  /// Throws ArgumentError naming `where` if the trajectory is not one of
  /// `model`: another robot name, other nq or nu, a contact the model does
  /// not have, or a force or non-empty impulse size other than the mode's
  /// constraint rows.
  void checkModel(const char* where, const multibody::Model& model) const;

 private:
  std::string robot_;
  int nq_ = 0, nu_ = 0;
  std::vector<Mode> modes_;
};

}  // namespace dircon::trajectory
