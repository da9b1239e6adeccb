// The analytic derivatives (rnea_derivatives.h, constraint_derivatives.h,
// analytic_derivatives.h) against the autodiff reference, to 1e-10 relative
// to the reference's largest entry, and against central differences
// (derivative_check.h tolerances), on every robot, every active set of
// contactSets() (the sets the benchmarks use) and seeded random states
// (seeds printed, see robot_cases.h).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "derivative_check.h"
#include "multibody/analytic_derivatives.h"
#include "multibody/jacobian.h"
#include "robot_cases.h"

using namespace dircon::multibody;
using namespace dircon::multibody::testing;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

/// Agreement of analytic and autodiff: 1e-10 relative.
constexpr double kAdTolerance = 1e-10;

/// τ(q, v) = ID(q, v, a) − τ_p(q, v) at fixed a, over z = (q, v).
struct TauOfState {
  const Model& model;
  Data<AD>& data;
  const VectorXd& a;
  template <class S>
  void operator()(const VecX<S>& z, VecX<S>& out) const {
    const int n = model.nv();
    forwardKinematics(model, data, z.head(n), z.tail(n));
    out = inverseDynamics(model, data, a);
    out -= passiveForces<AD>(model, z.head(n), z.tail(n));
  }
};

/// [J(q)ᵀλ (nv); J a + J̇v (d); J(q) w (d)] at fixed λ, a, w, over z = (q, v).
struct ConstraintTermsOfState {
  const Model& model;
  Data<AD>& data;
  const ConstraintSet& set;
  const VectorXd& lambda;
  const VectorXd& a;
  const VectorXd& w;
  template <class S>
  void operator()(const VecX<S>& z, VecX<S>& out) const {
    const int n = model.nv(), d = static_cast<int>(lambda.size());
    forwardKinematics(model, data, z.head(n), z.tail(n));
    MatX<AD> J;
    VecX<AD> Jdotv;
    constraintKinematics<AD>(model, data, set, nullptr, &J, &Jdotv);
    out.resize(n + 2 * d);
    out.head(n) = J.transpose() * lambda.cast<AD>();
    out.segment(n, d) = Jdotv + J * a.cast<AD>();
    out.tail(d) = J * w.cast<AD>();
  }
};

VectorXd randomVector(int size, double scale, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  return scale * VectorXd::NullaryExpr(size, [&] { return unit(rng); });
}

VectorXd stack(const VectorXd& a, const VectorXd& b) {
  VectorXd z(a.size() + b.size());
  z << a, b;
  return z;
}

/// A state-dependent extra random vector stream (a, w, γ) for one case.
std::mt19937 extraRng(const Model& model, const SampleState& s) {
  return std::mt19937(caseSeed(model.name) ^ static_cast<unsigned>(1e6 * std::abs(s.q(0))));
}

/// Analytic ∂τ/∂(q, v) into rd and the autodiff one into G (nv x 2nv) at s and a.
void tauDerivatives(const Model& model, const SampleState& s, const VectorXd& a, RneaDerivativeData& rd,
                    MatrixXd& G) {
  Data<double> d(model);
  inverseDynamicsDerivatives(model, d, rd, s.q, s.v, a);
  Data<AD> dad(model);
  autodiffJacobian(TauOfState{model, dad, a}, stack(s.q, s.v), nullptr, G);
}

}  // namespace

TEST(AnalyticDerivatives, InverseDynamicsMatchesAutodiffAndFiniteDifferences) {
  forEveryCase([](const Model& model, const NamedSet&, const SampleState& s) {
    const int n = model.nv();
    std::mt19937 rng = extraRng(model, s);
    const VectorXd a = randomVector(n, 3.0, rng);
    RneaDerivativeData rd(model);
    MatrixXd G;
    tauDerivatives(model, s, a, rd, G);
    EXPECT_TRUE(matricesAgreeRelative("dtau/dq", rd.dtau_dq, G.leftCols(n), kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dtau/dv", rd.dtau_dv, G.rightCols(n), kAdTolerance));
    const MatrixXd F = centralDifference([&](const VectorXd& z) {
      Data<double> dd(model);
      forwardKinematics(model, dd, z.head(n), z.tail(n));
      return VectorXd(inverseDynamics(model, dd, a) - passiveForces<double>(model, z.head(n), z.tail(n)));
    }, stack(s.q, s.v));
    EXPECT_TRUE(matricesAgree("dtau/dq (fd)", rd.dtau_dq, F.leftCols(n)));
    EXPECT_TRUE(matricesAgree("dtau/dv (fd)", rd.dtau_dv, F.rightCols(n)));
  });
}

TEST(AnalyticDerivatives, ConstraintTermsMatchAutodiff) {
  forEveryCase([](const Model& model, const NamedSet& ns, const SampleState& s) {
    const int n = model.nv(), dr = static_cast<int>(s.lambda.size());
    if (dr == 0) return;
    std::mt19937 rng = extraRng(model, s);
    const VectorXd a = randomVector(n, 3.0, rng), w = randomVector(n, 1.0, rng);
    Data<double> d(model);
    forwardKinematics(model, d, s.q, s.v);
    inverseDynamics(model, d, a);
    MatrixXd dJTl, dJw, dalpha_dq, dalpha_dv, dpsi;
    constraintForceDerivative(model, d, ns.set, s.lambda, dJTl);
    constraintVelocityDerivative(model, d, ns.set, w, dJw);
    constraintVelocityDerivative(model, d, ns.set, s.v, dpsi);
    constraintAccelerationDerivatives(model, d, ns.set, dalpha_dq, dalpha_dv);
    Data<AD> dad(model);
    MatrixXd G, Gpsi;
    autodiffJacobian(ConstraintTermsOfState{model, dad, ns.set, s.lambda, a, w}, stack(s.q, s.v), nullptr, G);
    autodiffJacobian(ConstraintTermsOfState{model, dad, ns.set, s.lambda, a, s.v}, stack(s.q, s.v), nullptr, Gpsi);
    EXPECT_TRUE(matricesAgreeRelative("d(J^T lambda)/dq", dJTl, G.block(0, 0, n, n), kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("d(J a + Jdot v)/dq", dalpha_dq, G.block(n, 0, dr, n), kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("d(J a + Jdot v)/dv", dalpha_dv, G.block(n, n, dr, n), kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("d(J w)/dq", dJw, G.block(n + dr, 0, dr, n), kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("d(J v)/dq", dpsi, Gpsi.block(n + dr, 0, dr, n), kAdTolerance));
    // J(q)ᵀλ = ∂(λᵀφ)/∂q, so its q-derivative is a Hessian: symmetric.
    EXPECT_TRUE(matricesAgreeRelative("d(J^T lambda)/dq symmetric", dJTl, dJTl.transpose(), 1e-12, "transpose"));
  });
}

TEST(AnalyticDerivatives, ForwardDynamicsMatchesAutodiffAndFiniteDifferences) {
  forEveryCase([](const Model& model, const NamedSet& ns, const SampleState& s) {
    DerivativeWorkspace ws(model);
    ForwardDynamicsDerivatives an, ad;
    forwardDynamicsDerivativesAnalytic(model, ws, ns.set, s.q, s.v, s.u, s.lambda, an);
    forwardDynamicsDerivatives(model, ws, ns.set, s.q, s.v, s.u, s.lambda, ad);
    EXPECT_TRUE(matricesAgreeRelative("vdot", an.vdot, ad.vdot, 1e-14));
    EXPECT_TRUE(matricesAgreeRelative("dvdot/dq", an.dvdot_dq, ad.dvdot_dq, kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dvdot/dv", an.dvdot_dv, ad.dvdot_dv, kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dvdot/du", an.dvdot_du, ad.dvdot_du, kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dvdot/dlambda", an.dvdot_dlambda, ad.dvdot_dlambda, kAdTolerance));
    Data<double> d(model);
    const int n = model.nv();
    const MatrixXd F = centralDifference([&](const VectorXd& z) {
      return VectorXd(forwardDynamics(model, d, ns.set, z.head(n), z.tail(n), s.u, s.lambda));
    }, stack(s.q, s.v));
    EXPECT_TRUE(matricesAgree("dvdot/dq (fd)", an.dvdot_dq, F.leftCols(n)));
    EXPECT_TRUE(matricesAgree("dvdot/dv (fd)", an.dvdot_dv, F.rightCols(n)));
  });
}

TEST(AnalyticDerivatives, ConstrainedDynamicsMatchesAutodiffAndFiniteDifferences) {
  forEveryCase([](const Model& model, const NamedSet& ns, const SampleState& s) {
    const int n = model.nv(), m = model.nu();
    DerivativeWorkspace ws(model);
    ConstrainedDynamicsDerivatives an, ad;
    constrainedForwardDynamicsDerivativesAnalytic(model, ws, ns.set, s.q, s.v, s.u, an);
    constrainedForwardDynamicsDerivatives(model, ws, ns.set, s.q, s.v, s.u, ad);
    EXPECT_EQ(an.rank, ad.rank);
    EXPECT_TRUE(matricesAgreeRelative("vdot", an.vdot, ad.vdot, 1e-14));
    EXPECT_TRUE(matricesAgreeRelative("lambda", an.lambda, ad.lambda, 1e-14));
    EXPECT_TRUE(matricesAgreeRelative("dvdot/dq", an.dvdot_dq, ad.dvdot_dq, kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dvdot/dv", an.dvdot_dv, ad.dvdot_dv, kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dvdot/du", an.dvdot_du, ad.dvdot_du, kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dlambda/dq", an.dlambda_dq, ad.dlambda_dq, kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dlambda/dv", an.dlambda_dv, ad.dlambda_dv, kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dlambda/du", an.dlambda_du, ad.dlambda_du, kAdTolerance));
    // Central differences of [v̇; λ] over (q, v, u), at constant rank.
    Data<double> d(model);
    bool rank_changed = false;
    const MatrixXd F = centralDifference([&](const VectorXd& z) {
      const auto r = constrainedForwardDynamics(model, d, ns.set, z.head(n), z.segment(n, n), z.tail(m));
      rank_changed |= r.rank != an.rank;
      return stack(r.vdot, r.lambda);
    }, stack(stack(s.q, s.v), s.u));
    ASSERT_FALSE(rank_changed) << "rank of J changes within the finite-difference stencil";
    const int dl = static_cast<int>(an.lambda.size());
    EXPECT_TRUE(matricesAgree("dvdot/dq (fd)", an.dvdot_dq, F.block(0, 0, n, n)));
    EXPECT_TRUE(matricesAgree("dvdot/dv (fd)", an.dvdot_dv, F.block(0, n, n, n)));
    EXPECT_TRUE(matricesAgree("dlambda/dq (fd)", an.dlambda_dq, F.block(n, 0, dl, n)));
    EXPECT_TRUE(matricesAgree("dlambda/dv (fd)", an.dlambda_dv, F.block(n, n, dl, n)));
  });
}

// The DIRCON-facing bundle against the autodiff pieces it replaces.
TEST(AnalyticDerivatives, DynamicsPointDerivativesMatchAutodiff) {
  forEveryCase([](const Model& model, const NamedSet& ns, const SampleState& s) {
    const int n = model.nv(), m = model.nu(), dr = static_cast<int>(s.lambda.size());
    std::mt19937 rng = extraRng(model, s);
    const VectorXd gamma = randomVector(dr, 1.0, rng);
    VectorXd z(2 * n + m + dr);
    z << s.q, s.v, s.u, s.lambda;
    DerivativeWorkspace ws(model);
    DynamicsPointDerivatives an;
    dynamicsPointDerivatives(model, ws, ns.set, z, &gamma, true, an);
    ForwardDynamicsDerivatives ad;
    forwardDynamicsDerivatives(model, ws, ns.set, s.q, s.v, s.u, s.lambda, ad);
    MatrixXd D(n, 2 * n + m + dr);
    D << ad.dvdot_dq, ad.dvdot_dv, ad.dvdot_du, ad.dvdot_dlambda;
    EXPECT_TRUE(matricesAgreeRelative("vdot", an.vdot, ad.vdot, 1e-14));
    EXPECT_TRUE(matricesAgreeRelative("D", an.D, D, kAdTolerance));
    Data<double> d(model);
    forwardKinematics(model, d, s.q);
    MatrixXd J;
    constraintKinematics<double>(model, d, ns.set, nullptr, &J, nullptr);
    EXPECT_TRUE(matricesAgreeRelative("J", an.J, J, 1e-15, "constraintKinematics"));
    Data<AD> dad(model);
    MatrixXd G, Gg;
    autodiffJacobian(ConstraintTermsOfState{model, dad, ns.set, s.lambda, ad.vdot, s.v}, stack(s.q, s.v), nullptr, G);
    autodiffJacobian(ConstraintTermsOfState{model, dad, ns.set, gamma, ad.vdot, s.v}, stack(s.q, s.v), nullptr, Gg);
    EXPECT_TRUE(matricesAgreeRelative("dalpha/dx", an.dalpha_dx, G.middleRows(n, dr), kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dpsi/dq", an.dpsi_dq, G.block(n + dr, 0, dr, n), kAdTolerance));
    if (dr > 0) EXPECT_TRUE(matricesAgreeRelative("d(J^T gamma)/dq", an.dJTgamma_dq, Gg.topLeftCorner(n, n), kAdTolerance));
    else EXPECT_TRUE(an.dJTgamma_dq.isZero(0.0));
    // Without rates or γ: empty rate blocks, zero Jᵀγ term, the same D.
    DynamicsPointDerivatives bare;
    dynamicsPointDerivatives(model, ws, ns.set, z, nullptr, false, bare);
    EXPECT_EQ(bare.dalpha_dx.rows(), 0);
    EXPECT_EQ(bare.dpsi_dq.rows(), 0);
    EXPECT_TRUE(bare.dJTgamma_dq.isZero(0.0));
    EXPECT_TRUE(bare.D == an.D) << "D differs with and without rates";
  });
}

// The comparisons can fail: on planar_biped (ankle springs and dampers, four
// contacts), dropping the passive terms, or perturbing any single entry of an
// analytic block by 1e-8 of its scale (100x the tolerance), is reported.
TEST(AnalyticDerivatives, WrongTermsAreDetected) {
  const Model model = loadModel(std::string(DIRCON_ROBOTS_DIR) + "/planar_biped/model.yaml");
  ASSERT_GT(model.stiffness.cwiseAbs().maxCoeff(), 0.0);
  ASSERT_GT(model.damping.cwiseAbs().maxCoeff(), 0.0);
  const NamedSet all = contactSets(model).back();
  const unsigned seed = caseSeed("planar_biped/wrong_terms");
  RecordProperty("seed", std::to_string(seed));
  std::cout << "[ seed ] " << seed << "\n";
  std::mt19937 rng(seed);
  const SampleState s = sampleState(model, all.set, rng);
  const int n = model.nv();
  const VectorXd a = randomVector(n, 3.0, rng);
  RneaDerivativeData rd(model);
  MatrixXd G;
  tauDerivatives(model, s, a, rd, G);
  ASSERT_TRUE(matricesAgreeRelative("dtau/dq", rd.dtau_dq, G.leftCols(n), kAdTolerance));
  MatrixXd no_spring = rd.dtau_dq, no_damper = rd.dtau_dv;
  no_spring.diagonal() -= model.stiffness;
  no_damper.diagonal() -= model.damping;
  EXPECT_FALSE(matricesAgreeRelative("dtau/dq without springs", no_spring, G.leftCols(n), kAdTolerance));
  EXPECT_FALSE(matricesAgreeRelative("dtau/dv without dampers", no_damper, G.rightCols(n), kAdTolerance));

  DerivativeWorkspace ws(model);
  ConstrainedDynamicsDerivatives an, ad;
  constrainedForwardDynamicsDerivativesAnalytic(model, ws, all.set, s.q, s.v, s.u, an);
  constrainedForwardDynamicsDerivatives(model, ws, all.set, s.q, s.v, s.u, ad);
  const std::vector<std::pair<const MatrixXd*, const MatrixXd*>> blocks = {
      {&an.dvdot_dq, &ad.dvdot_dq}, {&an.dvdot_dv, &ad.dvdot_dv}, {&an.dlambda_dq, &ad.dlambda_dq},
      {&an.dlambda_dv, &ad.dlambda_dv}};
  for (const auto& [A, R] : blocks) {
    ASSERT_TRUE(matricesAgreeRelative("block", *A, *R, kAdTolerance));
    std::uniform_int_distribution<Eigen::Index> row(0, A->rows() - 1), col(0, A->cols() - 1);
    MatrixXd wrong = *A;
    const Eigen::Index i = row(rng), j = col(rng);
    wrong(i, j) += 1e-8 * R->cwiseAbs().maxCoeff();
    EXPECT_FALSE(matricesAgreeRelative("perturbed block", wrong, *R, kAdTolerance)) << "entry " << i << ", " << j;
  }
}

namespace {

/// The constraint-term and constrained-dynamics derivatives of `model` with
/// `set` active, analytic against autodiff, at kStatesPerSet sampled states.
void checkConstraintDerivatives(const Model& model, const ConstraintSet& set, const std::string& robot,
                                const std::string& what) {
  const unsigned seed = caseSeed(robot + "/" + what);
  std::cout << "[ case ] " << robot << " " << what << ", seed " << seed << "\n";
  std::mt19937 rng(seed);
  for (int k = 0; k < kStatesPerSet; ++k) {
    SCOPED_TRACE(robot + " seed " + std::to_string(seed) + " state " + std::to_string(k));
    const SampleState s = sampleState(model, set, rng);
    const int n = model.nv(), dr = static_cast<int>(s.lambda.size());
    const VectorXd a = randomVector(n, 3.0, rng), w = randomVector(n, 1.0, rng);
    Data<double> d(model);
    forwardKinematics(model, d, s.q, s.v);
    inverseDynamics(model, d, a);
    MatrixXd dJTl, dJw, dalpha_dq, dalpha_dv;
    constraintForceDerivative(model, d, set, s.lambda, dJTl);
    constraintVelocityDerivative(model, d, set, w, dJw);
    constraintAccelerationDerivatives(model, d, set, dalpha_dq, dalpha_dv);
    Data<AD> dad(model);
    MatrixXd G;
    autodiffJacobian(ConstraintTermsOfState{model, dad, set, s.lambda, a, w}, stack(s.q, s.v), nullptr, G);
    EXPECT_TRUE(matricesAgreeRelative("d(J^T lambda)/dq", dJTl, G.block(0, 0, n, n), kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("d(J a + Jdot v)/dq", dalpha_dq, G.block(n, 0, dr, n), kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("d(J a + Jdot v)/dv", dalpha_dv, G.block(n, n, dr, n), kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("d(J w)/dq", dJw, G.block(n + dr, 0, dr, n), kAdTolerance));
    DerivativeWorkspace ws(model);
    ConstrainedDynamicsDerivatives an, ad;
    constrainedForwardDynamicsDerivativesAnalytic(model, ws, set, s.q, s.v, s.u, an);
    constrainedForwardDynamicsDerivatives(model, ws, set, s.q, s.v, s.u, ad);
    EXPECT_TRUE(matricesAgreeRelative("dvdot/dq", an.dvdot_dq, ad.dvdot_dq, kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dlambda/dq", an.dlambda_dq, ad.dlambda_dq, kAdTolerance));
    EXPECT_TRUE(matricesAgreeRelative("dlambda/dv", an.dlambda_dv, ad.dlambda_dv, kAdTolerance));
  }
}

}  // namespace

// Loop kinds the robots/ files do not use (a point-to-point loop between the
// feet, and a distance loop, on the 3D and the planar biped), with the
// contacts of one foot: analytic against autodiff.
TEST(AnalyticDerivatives, AllLoopKindsMatchAutodiff) {
  for (const bool planar : {false, true}) {
    const std::string robot = planar ? "planar_biped" : "biped3d";
    const std::string urdf_file = std::string(DIRCON_ROBOTS_DIR) + "/" + robot + "/" + robot + ".urdf";
    std::ifstream in(urdf_file);
    ASSERT_TRUE(in) << urdf_file;
    const std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ModelOptions options;
    options.planar = planar;
    options.floating_base = planar ? FloatingBase::kPlanar : FloatingBase::kSpatial;
    ModelOptions::LoopSpec feet;
    feet.name = "feet";
    feet.kind = LoopConstraint::Kind::kPointToPoint;
    feet.a = {"a", "left_foot", Eigen::Vector3d(0.1, 0.02, -0.05)};
    feet.b = {"b", "right_foot", Eigen::Vector3d(-0.05, -0.02, -0.05)};
    ModelOptions::LoopSpec rod;
    rod.name = "rod";
    rod.kind = LoopConstraint::Kind::kDistance;
    rod.a = {"c", "torso", Eigen::Vector3d(0.0, 0.0, 0.3)};
    rod.anchor_W = Eigen::Vector3d(0.4, 0.0, 1.5);
    rod.length = 0.8;
    options.loops = {feet, rod};
    options.contacts = {{"toe", "left_foot", Eigen::Vector3d(0.15, 0.05, -0.07)},
                        {"heel", "left_foot", Eigen::Vector3d(-0.08, -0.05, -0.07)}};
    options.home = {{"base_z", 0.9}};
    const Model model = buildModel(urdf, options, robot + "_with_loops");
    checkConstraintDerivatives(model, makeConstraintSet(model, {"toe", "heel"}), robot, "all_loop_kinds");
  }
}

// A URDF <mimic> (a joint-coupling row, linear in q: every derivative of its
// J is zero) with the other loop kinds: TALOS's grippers (four rows, one with
// multiplier -1.0731) on a floating base, analytic against autodiff.
TEST(AnalyticDerivatives, MimicJointCouplingsMatchAutodiff) {
  const Model model =
      loadModel(std::string(DIRCON_SOURCE_DIR) + "/tests/multibody/urdf_patterns/talos_full_pattern.yaml");
  ASSERT_EQ(model.loops.size(), 4u);
  checkConstraintDerivatives(model, makeConstraintSet(model, {}), "talos_full_pattern", "mimic");
}
