#pragma once
// One list of the multibody algorithms' most used specialisations, on the
// scalars double and AD, for compile time (src/multibody/README.md,
// "Explicit instantiations"): each header that defines the templates ends
// with the matching list as `extern template` declarations, so the TUs that
// call them do not instantiate and optimise them again, and
// instantiations_double.cpp / instantiations_ad.cpp instantiate them once.
// Only the macros are here; a specialisation not listed is instantiated
// implicitly where it is used, as before.
//
// DIRCON_MULTIBODY_*_INSTANTIATIONS(EXTERN, S): EXTERN is `extern` (the
// declarations) or empty (the definitions); S the scalar.

// Segment of a const vector, e.g. z.head(n) of a const VecX<S>&.
#define DIRCON_MB_SEGMENT(S) Eigen::Block<const VecX<S>, Eigen::Dynamic, 1, false>

// kinematics.h
#define DIRCON_MULTIBODY_KINEMATICS_INSTANTIATIONS(EXTERN, S)                                              \
  EXTERN template struct Data<S>;                                                                          \
  EXTERN template void forwardKinematics<S, VecX<S>>(const Model&, Data<S>&, const Eigen::MatrixBase<VecX<S>>&); \
  EXTERN template void forwardKinematics<S, DIRCON_MB_SEGMENT(S)>(                                         \
      const Model&, Data<S>&, const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&);                             \
  EXTERN template void forwardKinematics<S, VecX<S>, VecX<S>>(                                             \
      const Model&, Data<S>&, const Eigen::MatrixBase<VecX<S>>&, const Eigen::MatrixBase<VecX<S>>&);       \
  EXTERN template void forwardKinematics<S, DIRCON_MB_SEGMENT(S), DIRCON_MB_SEGMENT(S)>(                   \
      const Model&, Data<S>&, const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&,                              \
      const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&);                                                     \
  EXTERN template Vec3<S> pointPosition<S>(const Data<S>&, const PointOnBody&);                            \
  EXTERN template void pointJacobian<S>(const Model&, const Data<S>&, const PointOnBody&, Mat3X<S>&);      \
  EXTERN template Vec3<S> pointVelocity<S>(const Vec6<S>&, const Vec3<S>&);                                \
  EXTERN template Vec3<S> pointBiasAcceleration<S>(const Data<S>&, const PointOnBody&);

// constraints.h
#define DIRCON_MULTIBODY_CONSTRAINTS_INSTANTIATIONS(EXTERN, S) \
  EXTERN template void constraintKinematics<S>(const Model&, const Data<S>&, const ConstraintSet&, VecX<S>*, MatX<S>*, VecX<S>*);

// kkt.h
#define DIRCON_MULTIBODY_KKT_INSTANTIATIONS(EXTERN, S)                                                      \
  EXTERN template KktSolution<S> solveKkt<S>(const MatX<S>&, const VecX<S>&, const VecX<S>&, KktFactors<S>&); \
  EXTERN template VecX<S> leastNormForce<S, VecX<S>>(const KktFactors<S>&, const Eigen::MatrixBase<VecX<S>>&);

// dynamics.h
#define DIRCON_MULTIBODY_DYNAMICS_INSTANTIATIONS(EXTERN, S)                                                  \
  EXTERN template const MatX<S>& massMatrix<S>(const Model&, Data<S>&);                                      \
  EXTERN template const VecX<S>& inverseDynamics<S, VecX<S>>(const Model&, Data<S>&,                         \
                                                             const Eigen::MatrixBase<VecX<S>>&);             \
  EXTERN template VecX<S> biasForces<S, VecX<S>, VecX<S>>(const Model&, Data<S>&, const Eigen::MatrixBase<VecX<S>>&, \
                                                          const Eigen::MatrixBase<VecX<S>>&);                \
  EXTERN template VecX<S> biasForces<S, DIRCON_MB_SEGMENT(S), DIRCON_MB_SEGMENT(S)>(                         \
      const Model&, Data<S>&, const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&,                                \
      const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&);                                                       \
  EXTERN template VecX<S> solveSpd<S>(const MatX<S>&, const VecX<S>&);                                       \
  EXTERN template VecX<S> forwardDynamics<S, DIRCON_MB_SEGMENT(S), DIRCON_MB_SEGMENT(S), DIRCON_MB_SEGMENT(S), \
                                          DIRCON_MB_SEGMENT(S)>(                                             \
      const Model&, Data<S>&, const ConstraintSet&, const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&,          \
      const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&, const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&,        \
      const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&);                                                       \
  EXTERN template ConstrainedAccel<S> constrainedForwardDynamics<S, VecX<S>, VecX<S>, VecX<S>>(              \
      const Model&, Data<S>&, const ConstraintSet&, const Eigen::MatrixBase<VecX<S>>&,                       \
      const Eigen::MatrixBase<VecX<S>>&, const Eigen::MatrixBase<VecX<S>>&, KktFactors<S>&);                 \
  EXTERN template ConstrainedAccel<S> constrainedForwardDynamics<S, DIRCON_MB_SEGMENT(S), DIRCON_MB_SEGMENT(S), VecX<S>>( \
      const Model&, Data<S>&, const ConstraintSet&, const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&,          \
      const Eigen::MatrixBase<DIRCON_MB_SEGMENT(S)>&, const Eigen::MatrixBase<VecX<S>>&, KktFactors<S>&);

// Every list, for one scalar.
#define DIRCON_MULTIBODY_ALL_INSTANTIATIONS(EXTERN, S)  \
  DIRCON_MULTIBODY_KINEMATICS_INSTANTIATIONS(EXTERN, S) \
  DIRCON_MULTIBODY_CONSTRAINTS_INSTANTIATIONS(EXTERN, S) \
  DIRCON_MULTIBODY_KKT_INSTANTIATIONS(EXTERN, S)        \
  DIRCON_MULTIBODY_DYNAMICS_INSTANTIATIONS(EXTERN, S)
