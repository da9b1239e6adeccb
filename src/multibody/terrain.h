#pragma once
// The terrain a robot walks on: a height function z = h(x, y) of the
// horizontal position in world W, and the outward unit normal n_W it owns at
// each point. It serves the guards of hybrid trajectories (paper §III-A.2: a
// contact that becomes active touches the terrain, inactive ones stay above
// it), the surface normals of the contact rows, and the simulator's touchdown
// roots. Two kinds exist:
//   flat  h(x, y) = z0
//   step  h(x, y) = z0 + step_height  for x >= step_x,  z0 otherwise
// (a step along world x; its riser is vertical, so the top and the ground both
// have n_W = +z, and the height is piecewise constant, hence ∂h/∂x = ∂h/∂y = 0
// away from the riser).
//
// Templated on the scalar so the same gap function gives values in double and
// derivatives with autodiff.
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>

namespace dircon::multibody {

struct Terrain {
  enum class Kind { kFlat, kStep };
  Kind kind = Kind::kFlat;
  double z0 = 0.0;           ///< m, ground height
  double step_x = 0.0;       ///< m, world x of the riser (kStep only)
  double step_height = 0.0;  ///< m, rise of the step (kStep only), may be negative

  static Terrain flat(double z0 = 0.0) { return Terrain{Kind::kFlat, z0, 0.0, 0.0}; }
  static Terrain step(double step_x, double step_height, double z0 = 0.0) {
    return Terrain{Kind::kStep, z0, step_x, step_height};
  }

  /// Terrain height h(x, y) [m]. On the riser (x == step_x) the top counts.
  template <class S>
  S height(const S& x, const S& /*y*/) const {
    if (kind == Kind::kStep && x >= S(step_x)) return S(z0 + step_height);
    return S(z0);
  }

  /// Outward unit normal n_W at (x, y): +z for both kinds (the riser is never
  /// a contact surface here).
  Eigen::Vector3d normal(double /*x*/, double /*y*/) const { return Eigen::Vector3d::UnitZ(); }

  /// Signed gap of a world point p_W above the terrain along the normal,
  /// g = p_z - h(p_x, p_y) (> 0 above, 0 touching, < 0 penetrating) [m].
  template <class S>
  S gap(const Eigen::Matrix<S, 3, 1>& p_W) const {
    return p_W(2) - height(p_W(0), p_W(1));
  }

  /// Signed Euclidean distance of p_W to the terrain as a solid [m] (> 0
  /// outside, < 0 inside: minus the penetration depth). The solid is
  /// {z ≤ h(x, y)}: for a step, the ground plus the step as a box with a
  /// vertical riser, so a point inside the step near its riser is as deep
  /// as its distance to the riser, and a point outside it near its top
  /// corner is as far as its distance to that edge. Unlike gap(), which is
  /// the vertical distance (the NLP's guard, equivalent in sign), this is a
  /// metric depth; for the audit of plans (trajectory/audit.h).
  double signedDistance(const Eigen::Vector3d& p_W) const {
    const double z = p_W(2);
    if (kind == Kind::kFlat || step_height == 0.0) return z - z0;
    const double lo = std::min(z0, z0 + step_height), hi = std::max(z0, z0 + step_height);
    const double side = step_height > 0.0 ? p_W(0) - step_x : step_x - p_W(0);  // >= 0 on the high side
    if (side >= 0.0) {   // above the high level: its top; below: out through the top or the riser
      if (z >= hi) return z - hi;
      const double riser = z > lo ? side : std::hypot(side, lo - z);
      return -std::min(hi - z, riser);
    }
    if (z <= lo) return z - lo;  // inside the low level's ground: out through its surface
    return std::min(z - lo, std::hypot(side, std::max(0.0, z - hi)));
  }

  std::string describe() const {
    if (kind == Kind::kFlat) return "flat (z0 = " + std::to_string(z0) + " m)";
    return "step (x >= " + std::to_string(step_x) + " m rises " + std::to_string(step_height) +
           " m above z0 = " + std::to_string(z0) + " m)";
  }
};

}  // namespace dircon::multibody
