#pragma once
// Small spatial-algebra helpers, templated on the scalar type.
//
// Convention (Featherstone, all quantities expressed in the world frame W):
// a spatial motion vector is [omega; v_O] where v_O is the velocity of the
// body-fixed point that is momentarily at the world origin; a spatial force is
// [n_O; f] (moment about the origin, then force).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dircon::multibody {

template <class S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S> using Vec6 = Eigen::Matrix<S, 6, 1>;
template <class S> using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S> using Mat3X = Eigen::Matrix<S, 3, Eigen::Dynamic>;

/// Rotation by angle `theta` about the unit axis `a` (Rodrigues).
template <class S>
Mat3<S> axisAngle(const Eigen::Vector3d& a, const S& theta) {
  using std::cos;
  using std::sin;
  const S c = cos(theta), s = sin(theta);
  const S t = S(1.0) - c;
  Mat3<S> R;
  R(0, 0) = c + a.x() * a.x() * t;
  R(0, 1) = a.x() * a.y() * t - a.z() * s;
  R(0, 2) = a.x() * a.z() * t + a.y() * s;
  R(1, 0) = a.y() * a.x() * t + a.z() * s;
  R(1, 1) = c + a.y() * a.y() * t;
  R(1, 2) = a.y() * a.z() * t - a.x() * s;
  R(2, 0) = a.z() * a.x() * t - a.y() * s;
  R(2, 1) = a.z() * a.y() * t + a.x() * s;
  R(2, 2) = c + a.z() * a.z() * t;
  return R;
}

/// Spatial motion cross product: (V x) M.
template <class S>
inline Vec6<S> crossMotion(const Vec6<S>& V, const Vec6<S>& M) {
  Vec6<S> r;
  const auto w = V.template head<3>();
  const auto vo = V.template tail<3>();
  r.template head<3>() = w.cross(M.template head<3>());
  r.template tail<3>() = vo.cross(M.template head<3>()) + w.cross(M.template tail<3>());
  return r;
}

/// Spatial force cross product: (V x*) F.
template <class S>
inline Vec6<S> crossForce(const Vec6<S>& V, const Vec6<S>& F) {
  Vec6<S> r;
  const auto w = V.template head<3>();
  const auto vo = V.template tail<3>();
  r.template head<3>() = w.cross(F.template head<3>()) + vo.cross(F.template tail<3>());
  r.template tail<3>() = w.cross(F.template tail<3>());
  return r;
}

/// Rigid-body inertia expressed about the world origin:
/// mass m, first moment h = m c_W and rotational inertia about the origin
/// I_O = I_C - m [c]x^2.  Spatial inertia [[I_O, [h]x], [[h]x^T, m 1]].
template <class S>
struct SpatialInertia {
  double m = 0.0;  ///< masses are constants: keeping m a double saves AD work
  Vec3<S> h = Vec3<S>::Zero();
  Mat3<S> I = Mat3<S>::Zero();

  /// Spatial momentum I * V.
  Vec6<S> operator*(const Vec6<S>& V) const {
    Vec6<S> r;
    const auto w = V.template head<3>();
    const auto v = V.template tail<3>();
    r.template head<3>() = I * w + h.cross(v);
    r.template tail<3>() = m * v - h.cross(w);
    return r;
  }
  SpatialInertia& operator+=(const SpatialInertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
  void setZero() {
    m = 0.0;
    h.setZero();
    I.setZero();
  }
};

/// Skew-symmetric matrix [a]x.
template <class S>
Mat3<S> skew(const Vec3<S>& a) {
  Mat3<S> K;
  K << S(0), -a.z(), a.y(), a.z(), S(0), -a.x(), -a.y(), a.x(), S(0);
  return K;
}

}  // namespace dircon::multibody
