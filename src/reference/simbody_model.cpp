// Simbody reference model; the maths is in simbody_model.h.
//
// Debian's Simbody 3.7 libraries are built WITHOUT NDEBUG, and SimTKcommon's
// StateImpl.h adds debug-only data members under #ifndef NDEBUG. Including
// <Simbody.h> with NDEBUG defined (our Release builds) therefore compiles
// inline State code against a different class layout than the library's and
// crashes in realizeTopology(). Simbody is included first with NDEBUG
// undefined; NDEBUG is then restored for everything else in this file.
#ifdef NDEBUG
#define DIRCON_SIMBODY_RESTORE_NDEBUG
#undef NDEBUG
#endif
#include <Simbody.h>
#ifdef DIRCON_SIMBODY_RESTORE_NDEBUG
#define NDEBUG
#include <cassert>  // re-reads NDEBUG: assert() is off again below
#undef DIRCON_SIMBODY_RESTORE_NDEBUG
#endif

#include "reference/simbody_model.h"

#include <Eigen/LU>

#include "common/check.h"
#include "common/error.h"

namespace dircon::reference {

using multibody::Body;
using multibody::FloatingBase;
using multibody::JointType;
using multibody::LoopConstraint;
using multibody::Model;
using multibody::PointOnBody;

namespace {

SimTK::Vec3 toSim(const Eigen::Vector3d& a) { return {a.x(), a.y(), a.z()}; }
Eigen::Vector3d toEigen(const SimTK::Vec3& a) { return {a[0], a[1], a[2]}; }

SimTK::Rotation toSim(const Eigen::Matrix3d& R) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
  return SimTK::Rotation(m);  // nearest rotation; ours is orthonormal to rounding
}

Eigen::Matrix3d toEigen(const SimTK::Mat33& m) {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = m(i, j);
  return R;
}

Eigen::MatrixXd toEigen(const SimTK::Matrix& m) {
  Eigen::MatrixXd r(m.nrow(), m.ncol());
  for (int i = 0; i < m.nrow(); ++i)
    for (int j = 0; j < m.ncol(); ++j) r(i, j) = m(i, j);
  return r;
}

Eigen::VectorXd toEigen(const SimTK::Vector& v) {
  Eigen::VectorXd r(v.size());
  for (int i = 0; i < v.size(); ++i) r(i) = v[i];
  return r;
}

SimTK::Vector toSim(const Eigen::VectorXd& v) {
  SimTK::Vector r(static_cast<int>(v.size()));
  for (int i = 0; i < v.size(); ++i) r[i] = v(i);
  return r;
}

/// Body with our mass properties: inertia about the body origin
/// I_O = I_cm + m (|c|² 1 - c cᵀ).
SimTK::Body::Rigid simbodyBody(const Body& b) {
  const Eigen::Matrix3d& I = b.I_Bcm;
  const SimTK::Inertia I_cm(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
  const SimTK::Vec3 c = toSim(b.com_B);
  return SimTK::Body::Rigid(SimTK::MassProperties(b.mass, c, I_cm.shiftFromMassCenter(c, b.mass)));
}

/// Index of the first body after the floating-base virtual chain; the root
/// body is the one before it and the base has (first - 1) coordinates.
int firstJointBody(FloatingBase fb) {
  switch (fb) {
    case FloatingBase::kNone: return 1;
    case FloatingBase::kPlanar: return 4;   // bodies base_x, base_z, base_pitch = root
    case FloatingBase::kSpatial: return 7;  // bodies base_x .. base_yaw = root
  }
  return 1;
}

}  // namespace

struct SimbodyModel::Impl {
  /// How one Simbody constraint contributes rows to our φ.
  struct Piece {
    SimTK::Constraint constraint;
    enum class Kind { kScalar, kBallInGround, kBallInAncestor, kRod } kind = Kind::kScalar;
    const PointOnBody* rod_point = nullptr;  ///< kRod: the moving end and the fixed anchor
    Eigen::Vector3d rod_anchor_W = Eigen::Vector3d::Zero();
  };

  const Model& model;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::Force::DiscreteForces inputs{forces, matter};
  std::vector<SimTK::MobilizedBody> mobod;  ///< per our body; invalid for virtual bodies
  SimTK::MobilizedBody root;                ///< floating-base root (Planar or Free)
  std::vector<std::vector<Piece>> loop_pieces, contact_pieces;
  SimTK::State state;
  int nv = 0;
  Eigen::MatrixXd N;       ///< u_sim = N v
  Eigen::VectorXd Ndot_v;  ///< Ṅ v
  Eigen::PartialPivLU<Eigen::MatrixXd> N_lu;

  explicit Impl(const Model& m) : model(m), nv(m.nv()) {
    const int nb = static_cast<int>(model.bodies.size());
    mobod.resize(nb);
    mobod[0] = matter.Ground();
    const int first = firstJointBody(model.floating_base);
    if (model.floating_base != FloatingBase::kNone) {
      const Body& rb = model.bodies[first - 1];
      if (model.floating_base == FloatingBase::kPlanar) {
        // F axes (e_z, e_x, e_y): Planar's z rotation is our pitch about y.
        SimTK::Mat33 R_GF_m(0, 1, 0,   //
                            0, 0, 1,   //
                            1, 0, 0);  // columns e_z, e_x, e_y
        const SimTK::Rotation R_GF(R_GF_m, true);
        root = SimTK::MobilizedBody::Planar(matter.Ground(), SimTK::Transform(R_GF), simbodyBody(rb),
                                            SimTK::Transform(R_GF));
      } else {
        root = SimTK::MobilizedBody::Free(matter.Ground(), simbodyBody(rb));
      }
      mobod[first - 1] = root;
      checkNoPassiveOnSpatialBase(first);
    }
    for (int b = first; b < nb; ++b) addJoint(b);
    addPassiveForces(first);
    const SimTK::Vec3 g = toSim(model.gravity_W);
    if (g.norm() > 0) SimTK::Force::Gravity(forces, matter, g);
    for (const auto& L : model.loops) loop_pieces.push_back(loopPieces(L));
    for (const auto& C : model.contacts) contact_pieces.push_back(pointToGround(C, Eigen::Vector3d::Zero()));
    system.realizeTopology();
    state = system.getDefaultState();
    system.realizeModel(state);
    if (matter.getNumMobilities() != nv)
      throw ArgumentError(model.name + ": Simbody has " + std::to_string(matter.getNumMobilities()) +
                          " mobilities, our model " + std::to_string(nv));
  }

  void checkNoPassiveOnSpatialBase(int first) const {
    if (model.floating_base != FloatingBase::kSpatial) return;
    for (int i = 0; i < first - 1; ++i)
      if (model.stiffness(i) != 0.0 || model.damping(i) != 0.0)
        throw ArgumentError(model.name + ": SimbodyModel cannot represent a spring or damper on spatial-base "
                            "coordinate '" + model.bodies[i + 1].joint_name + "'");
  }

  void addJoint(int b) {
    const Body& body = model.bodies[b];
    if (mobod[body.parent].isEmptyHandle())
      throw ArgumentError(model.name + ": body '" + body.name + "' hangs from a virtual body");
    const bool pin = body.joint_type == JointType::kRevolute;
    // R_JA takes the mobilizer axis (z for Pin, x for Slider) onto a_J.
    const SimTK::Rotation R_JA(SimTK::UnitVec3(toSim(body.axis_J)), SimTK::CoordinateAxis(pin ? 2 : 0));
    const SimTK::Transform X_PF(toSim(body.R_PJ) * R_JA, toSim(body.p_PJ));
    const SimTK::Transform X_BM(R_JA);
    if (pin)
      mobod[b] = SimTK::MobilizedBody::Pin(mobod[body.parent], X_PF, simbodyBody(body), X_BM);
    else
      mobod[b] = SimTK::MobilizedBody::Slider(mobod[body.parent], X_PF, simbodyBody(body), X_BM);
  }

  /// (mobilizer, which q/u) of our coordinate i, for coordinates that map 1:1
  /// (joints and the planar base).
  std::pair<SimTK::MobilizedBody, int> coordinate(int i) const {
    if (model.floating_base == FloatingBase::kPlanar && i < 3) {
      static const int which[3] = {2, 1, 0};  // x -> t_y, z -> t_x, pitch -> θ
      return {root, which[i]};
    }
    return {mobod[i + 1], 0};
  }

  void addPassiveForces(int first) {
    const int base = model.floating_base == FloatingBase::kSpatial ? first - 1 : 0;
    for (int i = base; i < nv; ++i) {
      const auto [mb, which] = coordinate(i);
      if (model.stiffness(i) != 0.0)
        SimTK::Force::MobilityLinearSpring(forces, mb, which, model.stiffness(i), model.q_rest(i));
      if (model.damping(i) != 0.0) SimTK::Force::MobilityLinearDamper(forces, mb, which, model.damping(i));
    }
  }

  const SimTK::MobilizedBody& bodyOf(const PointOnBody& C) const {
    if (C.body < 0 || C.body >= static_cast<int>(mobod.size()) || mobod[C.body].isEmptyHandle())
      throw ArgumentError(model.name + ": point '" + C.name + "' is on a body Simbody does not have");
    return mobod[C.body];
  }
  SimTK::MobilizedBody& updBodyOf(const PointOnBody& C) {
    bodyOf(C);
    return mobod[C.body];
  }

  Piece disabled(SimTK::Constraint c, Piece::Kind kind) {
    c.setDisabledByDefault(true);
    Piece p;
    p.constraint = c;
    p.kind = kind;
    return p;
  }

  /// Holds point C at anchor_W (only its acceleration matters at runtime).
  std::vector<Piece> pointToGround(const PointOnBody& C, const Eigen::Vector3d& anchor_W) {
    SimTK::MobilizedBody& ground = matter.updGround();
    SimTK::MobilizedBody& b = updBodyOf(C);
    std::vector<Piece> p;
    if (!model.planar()) {
      p.push_back(disabled(SimTK::Constraint::Ball(ground, toSim(anchor_W), b,
                                                   toSim(C.p_BC)),
                           Piece::Kind::kBallInGround));
    } else {
      for (int axis : model.constraint_axes) {
        const SimTK::UnitVec3 n(SimTK::Vec3(axis == 0, axis == 1, axis == 2));
        p.push_back(disabled(SimTK::Constraint::PointInPlane(ground, n, anchor_W(axis),
                                                             b, toSim(C.p_BC)),
                             Piece::Kind::kScalar));
      }
    }
    return p;
  }

  std::vector<Piece> loopPieces(const LoopConstraint& L) {
    switch (L.kind) {
      case LoopConstraint::Kind::kPointToWorld:
        return pointToGround(L.a, L.anchor_W);
      case LoopConstraint::Kind::kDistance: {
        SimTK::MobilizedBody& a = updBodyOf(L.a);
        Piece p = disabled(SimTK::Constraint::Rod(matter.updGround(), toSim(L.anchor_W), a, toSim(L.a.p_BC), L.length),
                           Piece::Kind::kRod);
        p.rod_point = &L.a;
        p.rod_anchor_W = L.anchor_W;
        return {p};
      }
      case LoopConstraint::Kind::kPointToPoint: {
        SimTK::MobilizedBody& a = updBodyOf(L.a);
        SimTK::MobilizedBody& b = updBodyOf(L.b);
        return {disabled(SimTK::Constraint::Ball(b, toSim(L.b.p_BC), a, toSim(L.a.p_BC)),
                         Piece::Kind::kBallInAncestor)};
      }
      case LoopConstraint::Kind::kJointCoupling:
        throw ArgumentError(model.name + ": loop '" + L.name +
                            "' couples two joints (a URDF <mimic>); the Simbody reference does not model it");
    }
    return {};
  }

  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    checkSize("SimbodyModel::setState", "q", q.size(), model.nq());
    checkSize("SimbodyModel::setState", "v", v.size(), nv);
    checkFinite("SimbodyModel::setState", "q", q);
    checkFinite("SimbodyModel::setState", "v", v);
    N.setZero(nv, nv);
    Ndot_v.setZero(nv);
    const int first = firstJointBody(model.floating_base);
    if (model.floating_base == FloatingBase::kSpatial) {
      // Free: q from the body-fixed XYZ rotation; u = [ω_WB; v_WB] in ground.
      const SimTK::Vec3 e(q(3), q(4), q(5)), edot(v(3), v(4), v(5));
      const SimTK::Rotation R_WB(SimTK::BodyRotationSequence, e[0], SimTK::XAxis, e[1], SimTK::YAxis, e[2],
                                 SimTK::ZAxis);
      root.setQToFitTransform(state, SimTK::Transform(R_WB, SimTK::Vec3(q(0), q(1), q(2))));
      // ω = NInv_P(e) ė; with ë = 0, ω̇ = d(NInv_P)/dt ė = -NInv_P Ṅ_P ω.
      const SimTK::Mat33 E = SimTK::Rotation::calcNInvForBodyXYZInParentFrame(e);
      const SimTK::Vec3 w = E * edot;
      const SimTK::Vec3 wdot = -(E * (SimTK::Rotation::calcNDotForBodyXYZInParentFrame(e, edot) * w));
      const int u0 = root.getFirstUIndex(state);
      N.block<3, 3>(u0, 3) = toEigen(E);
      N.block<3, 3>(u0 + 3, 0).setIdentity();
      Ndot_v.segment<3>(u0) = toEigen(wdot);
    } else if (model.floating_base == FloatingBase::kPlanar) {
      for (int i = 0; i < 3; ++i) setCoordinate(i, q(i));
    }
    for (int i = first - 1; i < nv; ++i) setCoordinate(i, q(i));
    const Eigen::VectorXd u = N * v;
    for (int k = 0; k < nv; ++k) state.updU()[k] = u(k);
    N_lu.compute(N);
    system.realize(state, SimTK::Stage::Dynamics);
  }

  /// Sets our coordinate i (1:1 kinds) and its column of N.
  void setCoordinate(int i, double qi) {
    const auto [mb, which] = coordinate(i);
    mb.setOneQ(state, which, qi);
    N(mb.getFirstUIndex(state) + which, i) = 1.0;
  }

  SimTK::MobilizedBodyIndex index(const PointOnBody& C) const { return bodyOf(C).getMobilizedBodyIndex(); }

  Eigen::Matrix3Xd stationJacobianSim(const PointOnBody& C) const {
    SimTK::Matrix JS;
    matter.calcStationJacobian(state, index(C), toSim(C.p_BC), JS);
    return toEigen(JS);
  }

  /// Simbody's residual H u̇ + C_sim(q, u) - f_applied(gravity, springs, dampers).
  Eigen::VectorXd residual(const SimTK::State& s, const Eigen::VectorXd& udot) const {
    SimTK::Vector r;
    matter.calcResidualForceIgnoringConstraints(s, system.getMobilityForces(s, SimTK::Stage::Dynamics),
                                                system.getRigidBodyForces(s, SimTK::Stage::Dynamics), toSim(udot),
                                                r);
    return toEigen(r);
  }
};

SimbodyModel::SimbodyModel(const Model& model) : impl_(std::make_unique<Impl>(model)) {}
SimbodyModel::~SimbodyModel() = default;

void SimbodyModel::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) { impl_->setState(q, v); }

const Eigen::MatrixXd& SimbodyModel::velocityMap() const { return impl_->N; }
const Eigen::VectorXd& SimbodyModel::velocityMapDotTimesV() const { return impl_->Ndot_v; }

Eigen::MatrixXd SimbodyModel::massMatrix() const {
  SimTK::Matrix M;
  impl_->matter.calcM(impl_->state, M);
  return impl_->N.transpose() * toEigen(M) * impl_->N;
}

Eigen::VectorXd SimbodyModel::biasForces() const {
  // Passive forces come in through f_applied, so C_ours = Nᵀ r(u̇ = Ṅv).
  // The discrete input forces are zero in the stored state.
  return impl_->N.transpose() * impl_->residual(impl_->state, impl_->Ndot_v);
}

Eigen::Vector3d SimbodyModel::pointPosition(const PointOnBody& C) const {
  return toEigen(impl_->bodyOf(C).findStationLocationInGround(impl_->state, toSim(C.p_BC)));
}

Eigen::Matrix3Xd SimbodyModel::pointJacobian(const PointOnBody& C) const {
  return impl_->stationJacobianSim(C) * impl_->N;
}

Eigen::Vector3d SimbodyModel::pointBiasAcceleration(const PointOnBody& C) const {
  const Eigen::Vector3d bias =
      toEigen(impl_->matter.calcBiasForStationJacobian(impl_->state, impl_->index(C), toSim(C.p_BC)));
  return bias + impl_->stationJacobianSim(C) * impl_->Ndot_v;
}

double SimbodyModel::kineticEnergy() const { return impl_->system.calcKineticEnergy(impl_->state); }
double SimbodyModel::potentialEnergy() const { return impl_->system.calcPotentialEnergy(impl_->state); }

SimbodyConstrainedAccel SimbodyModel::constrainedDynamics(const multibody::ConstraintSet& set,
                                                          const Eigen::VectorXd& u) const {
  const Impl& m = *impl_;
  checkSize("SimbodyModel::constrainedDynamics", "u", u.size(), m.model.nu());
  const int d = multibody::constraintRows(m.model, set);  // also validates the contact indices
  SimTK::State s = m.state;
  // Input: τ_ours = B u = Nᵀ f_sim.
  const Eigen::VectorXd f_sim = m.N_lu.transpose().solve(m.model.B * u);
  m.inputs.setAllMobilityForces(s, toSim(f_sim));
  std::vector<const std::vector<Impl::Piece>*> active;
  if (set.loops)
    for (const auto& p : m.loop_pieces) active.push_back(&p);
  for (int c : set.contacts) active.push_back(&m.contact_pieces[c]);
  for (const auto* pieces : active)
    for (const auto& p : *pieces) p.constraint.enable(s);
  m.system.realize(s, SimTK::Stage::Acceleration);

  SimbodyConstrainedAccel out;
  const Eigen::VectorXd udot = toEigen(s.getUDot());
  out.vdot = m.N_lu.solve(udot - m.Ndot_v);
  SimTK::Vector GtLambda;
  m.matter.multiplyByGTranspose(s, s.getMultipliers(), GtLambda);
  out.generalized_force = -(m.N.transpose() * toEigen(GtLambda));
  // λ_ours = -R_GA λ_sim, keeping our rows (the model's constraint axes).
  out.lambda.resize(d);
  int row = 0;
  for (const auto* pieces : active) {
    for (const auto& p : *pieces) {
      const Eigen::VectorXd lam = -toEigen(p.constraint.getMultipliersAsVector(s));
      if (p.kind == Impl::Piece::Kind::kScalar) {
        out.lambda(row++) = lam(0);
        continue;
      }
      if (p.kind == Impl::Piece::Kind::kRod) {
        // Simbody 3.7's Rod row is r̂ᵀ J_a (perr = |r| - L), ours rᵀ J_a.
        const Eigen::Vector3d r =
            toEigen(m.bodyOf(*p.rod_point).findStationLocationInGround(s, toSim(p.rod_point->p_BC))) - p.rod_anchor_W;
        out.lambda(row++) = lam(0) / r.norm();
        continue;
      }
      Eigen::Vector3d lam_G = lam.head<3>();
      if (p.kind == Impl::Piece::Kind::kBallInAncestor)
        lam_G = toEigen(p.constraint.getAncestorMobilizedBody().getBodyRotation(s).asMat33()) * lam_G;
      for (int axis : m.model.constraint_axes) out.lambda(row++) = lam_G(axis);
    }
  }
  if (row != d) throw ArgumentError(m.model.name + ": internal row count mismatch in SimbodyModel");
  return out;
}

Eigen::MatrixXd SimbodyModel::simulate(const multibody::ConstraintSet& set, const Eigen::VectorXd& u,
                                       const Eigen::VectorXd& x0, const Eigen::VectorXd& times, double accuracy) {
  Impl& m = *impl_;
  const char* where = "SimbodyModel::simulate";
  if (m.model.floating_base == FloatingBase::kSpatial)
    throw ArgumentError(std::string(where) + ": model '" + m.model.name + "' has a spatial floating base");
  checkSize(where, "u", u.size(), m.model.nu());
  checkSize(where, "x0", x0.size(), m.model.nx());
  checkFinite(where, "u", u);
  checkFinite(where, "x0", x0);
  checkFinite(where, "times", times);
  if (!(accuracy > 0.0)) throw ArgumentError(std::string(where) + ": argument 'accuracy' must be positive");
  for (Eigen::Index k = 0; k < times.size(); ++k)
    if (times(k) < 0.0 || (k > 0 && times(k) < times(k - 1)))
      throw ArgumentError(std::string(where) + ": argument 'times' must be non-negative and non-decreasing");
  multibody::constraintRows(m.model, set);  // validates the contact indices
  const int n = m.model.nq();
  setState(x0.head(n), x0.tail(n));
  SimTK::State s = m.state;
  const Eigen::VectorXd f_sim = m.N_lu.transpose().solve(m.model.B * u);  // τ = B u = Nᵀ f (N constant here)
  m.inputs.setAllMobilityForces(s, toSim(f_sim));
  if (set.loops)
    for (const auto& pieces : m.loop_pieces)
      for (const auto& p : pieces) p.constraint.enable(s);
  for (int c : set.contacts)
    for (const auto& p : m.contact_pieces[c]) p.constraint.enable(s);
  m.system.realize(s, SimTK::Stage::Acceleration);
  SimTK::RungeKuttaMersonIntegrator integ(m.system);
  integ.setAccuracy(accuracy);
  integ.setConstraintTolerance(accuracy / 10);
  integ.initialize(s);
  Eigen::MatrixXd out(2 * n, times.size());
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    // stepTo may return early (e.g. the first call reports the start).
    for (int guard = 0; integ.getTime() < times(k); ++guard) {
      if (guard > 1000000)
        throw std::runtime_error(std::string(where) + ": Simbody's integrator did not reach t = " +
                                 std::to_string(times(k)));
      integ.stepTo(times(k));
    }
    const SimTK::State& sk = integ.getState();
    Eigen::VectorXd uk(n);
    for (int i = 0; i < n; ++i) {
      const auto [mb, which] = m.coordinate(i);
      out(i, k) = mb.getOneQ(sk, which);
    }
    for (int i = 0; i < n; ++i) uk(i) = sk.getU()[i];
    out.col(k).tail(n) = m.N_lu.solve(uk);  // N is a constant permutation without a spatial base
  }
  return out;
}

}  // namespace dircon::reference
