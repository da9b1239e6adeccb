// Hybrid mode sequences (paper §III-A.2, eqs. 15-16): layout of jumps and
// shared contact anchors, a solved landing that passes the manifold check in
// each mode, and the errors for bad sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <Eigen/SVD>
#include <sstream>

#include "common/error.h"
#include "transcription/initial_guess.h"
#include "transcription/manifold_check.h"
#include "transcription/periodic.h"
#include "transcription/plan_trajectory.h"
#include "transcription/transcription.h"
#include "paper_problems.h"
#include "hybrid_systems.h"
#include "nlp_checks.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;

namespace {

using dircon::testing::planarWalk;
/// The initial-guess seed of the walking solve below (seedNominalGuess).
constexpr std::uint64_t kWalkSeed = 2;

mb::Model planarBiped() { return mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/planar_biped/model.yaml"); }

/// The anchor variables of contact `name` in mode j (global indices).
std::vector<int> anchorsOf(const Transcription& tr, int j, const std::string& name) {
  const ModeLayout& L = tr.layout(j);
  const mb::Model& model = tr.model();
  const int loop_rows = mb::constraintRows(model, mb::ConstraintSet{{}, true});
  std::vector<int> out;
  for (const RowTarget& t : L.targets) {
    if (t.anchor < 0) continue;
    const int c = L.set.contacts[(t.row - loop_rows) / model.pointDim()];
    if (model.contacts[c].name == name) out.push_back(L.anchor_vars[t.anchor]);
  }
  return out;
}

}  // namespace

TEST(Hybrid, StanceFootKeepsItsAnchorsAcrossModes) {
  const mb::Model model = planarBiped();
  Transcription tr(model, dircon::testing::bipedStepModes(model), {});
  ASSERT_EQ(tr.numModes(), 3);
  ASSERT_EQ(tr.numJumps(), 2);
  // Lift-off of the right foot: no impulse. Touchdown: impulse of all 4 contacts.
  EXPECT_FALSE(tr.jump(0).impact);
  EXPECT_EQ(tr.jump(0).impulse, -1);
  EXPECT_TRUE(tr.jump(1).impact);
  EXPECT_GE(tr.jump(1).impulse, 0);
  EXPECT_EQ(tr.jump(1).new_contacts, (std::vector<std::string>{"right_toe", "right_heel"}));
  // The left foot stands through all three modes: the same anchor variables
  // (in the plane one x per contact, on the rows kept at each mode's rank).
  auto foot = [&](int j, const std::string& side) {
    std::set<int> a;
    for (const char* part : {"_toe", "_heel"})
      for (int v : anchorsOf(tr, j, side + part)) a.insert(v);
    return a;
  };
  ASSERT_FALSE(foot(0, "left").empty());
  EXPECT_EQ(foot(0, "left"), foot(1, "left"));
  EXPECT_EQ(foot(0, "left"), foot(2, "left"));
  // The right foot lands elsewhere: new anchors in the last mode.
  const auto before = foot(0, "right"), after = foot(2, "right");
  ASSERT_FALSE(before.empty());
  ASSERT_FALSE(after.empty());
  for (int a : after) EXPECT_EQ(before.count(a), 0u);
}

TEST(Hybrid, BoxLandsOnItsFootAndPassesTheManifoldCheck) {
  // Known answers: the centre of mass falls freely for sqrt(2 drop / g); the
  // impulse stops the whole (vertical) robot, Λ_z = M sqrt(2 g drop), Λ_x = 0;
  // then it stands balanced at rest on its foot, λ_z = M g.
  const mb::Model model = dircon::testing::boxWithLeg();
  const double M = model.totalMass(), g = 9.81, drop = 0.3;
  for (Method method : {Method::kDircon, Method::kNaiveHermiteSimpson, Method::kBackwardEuler}) {
    TranscriptionOptions opt;
    opt.method = method;
    Transcription tr(model, dircon::testing::footDropModes(6), opt);
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(8);
    x0.head(4) << 0.0, 0.5 + drop, 0.0, 0.0;
    tr.fixState(0, 0, x0);
    tr.addEffortCost(Eigen::VectorXd::Ones(model.nu()));
    tr.addForceRegularization(1e-6);
    ManifoldCheck check;
    const SolveResult r = solveAndCheck(tr, IpoptOptions{}, {}, &check);
    const std::string what = toString(method);
    std::cout << what << ": " << toString(r.status) << ", " << r.iterations << " iterations\n";
    if (method == Method::kNaiveHermiteSimpson) {
      // Over-constrained (§III-A) on the standing mode: Ipopt may refuse it,
      // but a returned success must pass the check like the others.
      if (!isSuccess(r.status, true)) continue;
    }
    ASSERT_TRUE(isSuccess(r.status)) << what << ": " << r.message;
    EXPECT_TRUE(check.knots_ok()) << check.summary();
    EXPECT_TRUE(check.between_ok()) << check.summary();
    if (method == Method::kNaiveHermiteSimpson) continue;
    const ModeTrajectory flight = tr.extract(0, r.z), stand = tr.extract(1, r.z);
    const double T = flight.t(flight.t.size() - 1);
    // Hermite–Simpson integrates the parabola exactly; backward Euler is first order.
    const bool hs = method == Method::kDircon;
    EXPECT_NEAR(T, std::sqrt(2.0 * drop / g), hs ? 1e-6 : 0.03) << what;
    const Eigen::VectorXd Lambda = tr.impulse(0, r.z);
    ASSERT_EQ(Lambda.size(), 2);
    EXPECT_NEAR(Lambda(0), 0.0, 1e-6) << what;
    EXPECT_NEAR(Lambda(1), M * std::sqrt(2.0 * g * drop), hs ? 1e-4 : 0.1 * M * std::sqrt(2.0 * g * drop)) << what;
    EXPECT_LT(stand.x.col(0).tail(4).cwiseAbs().maxCoeff(), 1e-6) << what;  // at rest after the impact
    EXPECT_LT(flight.x(5, flight.x.cols() - 1), -2.0) << what;              // falling before it
    // (Backward Euler's dynamics use λ_{k+1}: its λ_0 only enters the cost.)
    for (int k = hs ? 0 : 1; k < stand.lambda.cols(); ++k)
      EXPECT_NEAR(stand.lambda(1, k), M * g, 1e-5) << what << " knot " << k;
  }
}

TEST(Hybrid, RefusesBadSequences) {
  const mb::Model model = planarBiped();
  auto modes = dircon::testing::bipedStepModes(model);
  {
    auto m = modes;
    m[2].name = m[0].name;
    EXPECT_THROW(Transcription(model, m, {}), dircon::ArgumentError);
  }
  {
    auto m = modes;
    m[1].contacts.push_back("left_hand");
    EXPECT_THROW(Transcription(model, m, {}), dircon::ArgumentError);
  }
  {
    auto m = modes;
    m[1].h_min = 0.2;
    m[1].h_max = 0.1;
    EXPECT_THROW(Transcription(model, m, {}), dircon::ArgumentError);
  }
  {
    auto m = modes;
    m[1].clearance["left_toe"] = 0.05;  // active in the mode
    EXPECT_THROW(Transcription(model, m, {}), dircon::ArgumentError);
  }
  {
    TranscriptionOptions opt;
    opt.terrain = mb::Terrain::flat(0.05);  // the swing foot's nominal pose is 5 cm inside the ground
    try {
      Transcription tr(model, modes, opt);
      ADD_FAILURE() << "a nominal pose inside the terrain was accepted";
    } catch (const dircon::ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("below the terrain"), std::string::npos) << e.what();
    }
  }
  {
    auto m = modes;  // the right foot lands at the jump into mode 2, whose nominal pose holds it 5 cm up
    m[2].q_nominal(model.jointIndex("base_z")) += 0.05;
    try {
      Transcription tr(model, m, {});
      ADD_FAILURE() << "a touchdown above the terrain at the nominal pose was accepted";
    } catch (const dircon::ArgumentError& e) {
      for (const char* part : {"mode 'double_again'", "contact 'right_", "touches down", "q_nominal", "above"})
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
  {
    auto m = modes;
    m[2].surface_height["left_toe"] = 0.1;  // the left foot stands through all modes at 0
    EXPECT_THROW(Transcription(model, m, {}), dircon::ArgumentError);
  }
}

/// The box dropped from 0.8 m onto its foot (footDropModes), first state
/// pinned, minimum effort with a 1e-6 force regularisation.
std::unique_ptr<Transcription> boxLanding(const mb::Model& model, Method method, int knots) {
  TranscriptionOptions opt;
  opt.method = method;
  auto tr = std::make_unique<Transcription>(model, dircon::testing::footDropModes(knots), opt);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(8);
  x0.head(4) << 0.0, 0.8, 0.0, 0.0;
  tr->fixState(0, 0, x0);
  tr->addEffortCost(Eigen::VectorXd::Ones(model.nu()));
  tr->addForceRegularization(1e-6);
  return tr;
}

TEST(Hybrid, SeededNominalGuessReplaysAndSolves) {
  // §V: constant nominal pose, white-noise inputs; the same seed gives the
  // same guess, and the landing solves from each of three seeds.
  const mb::Model model = dircon::testing::boxWithLeg();
  auto make = [&] { return boxLanding(model, Method::kDircon, 6); };
  auto a = make(), b = make();
  std::ostringstream log;
  seedNominalGuess(*a, 11, 5.0, &log);
  seedNominalGuess(*b, 11, 5.0, nullptr);
  EXPECT_NE(log.str().find("seed 11"), std::string::npos);
  EXPECT_EQ(a->problem().initialGuess(), b->problem().initialGuess());
  seedNominalGuess(*b, 12, 5.0, nullptr);
  const ModeLayout& L = a->layout(1);
  EXPECT_NE(a->problem().initialGuess()(L.u[2]), b->problem().initialGuess()(L.u[2]));
  EXPECT_EQ(a->problem().initialGuess().segment(L.x[2], 4), Eigen::Vector4d(0.0, 0.5, 0.0, 0.0));  // nominal pose
  EXPECT_EQ(a->problem().initialGuess()(a->layout(0).x[0] + 1), 0.8);  // the pinned first state stays
  EXPECT_THROW(seedNominalGuess(*a, 1, -1.0, nullptr), dircon::ArgumentError);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    auto tr = make();
    seedNominalGuess(*tr, seed, 5.0, &std::cout);
    IpoptOptions ipopt;
    ipopt.limited_memory_max_history = 20;  // see src/transcription/README.md, "Known answer"
    ManifoldCheck check;
    const SolveResult r = solveAndCheck(*tr, ipopt, {}, &check);
    std::cout << "seed " << seed << ": " << toString(r.status) << ", " << r.iterations << " iterations\n";
    EXPECT_TRUE(isSuccess(r.status)) << "seed " << seed << ": " << r.message;
    EXPECT_NEAR(tr->impulse(0, r.z)(1), model.totalMass() * std::sqrt(2.0 * 9.81 * 0.3), 1e-4) << "seed " << seed;
  }
}

TEST(Hybrid, MirrorMapIsCheckedAndPeriodicityHoldsForAMirroredTranslatedState) {
  const mb::Model model = planarBiped();
  const MirrorMap M = MirrorMap::fromNames(
      model, {{"left_hip", "right_hip"}, {"left_knee", "right_knee"}, {"left_ankle", "right_ankle"}}, {});
  ASSERT_TRUE(model.mirror.has_value());  // the model file's map is the same
  EXPECT_EQ(model.mirror->permutation, M.permutation);
  EXPECT_EQ(model.mirror->sign, M.sign);
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(model.nx(), 0.1, 1.7);
  EXPECT_EQ(M.apply(M.apply(x)), x);
  EXPECT_EQ(M.apply(x)(model.jointIndex("left_knee")), x(model.jointIndex("right_knee")));
  // Bad maps: wrong size, not an involution (a 3-cycle), a sign that is not ±1, a double swap.
  MirrorMap bad = M;
  bad.permutation.pop_back();
  EXPECT_THROW(bad.validate(model, "test"), dircon::ArgumentError);
  bad = M;
  const int a = model.jointIndex("left_hip"), b = model.jointIndex("right_hip"), c = model.jointIndex("back");
  bad.permutation[a] = b;
  bad.permutation[b] = c;
  bad.permutation[c] = a;
  EXPECT_THROW(bad.validate(model, "test"), dircon::ArgumentError);
  bad = M;
  bad.sign(c) = 0.5;
  EXPECT_THROW(bad.validate(model, "test"), dircon::ArgumentError);
  bad = M;
  bad.sign(a) = -1.0;  // s_a s_π(a) = −1: mirroring twice flips the hips
  EXPECT_THROW(bad.validate(model, "test"), dircon::ArgumentError);
  EXPECT_THROW(MirrorMap::fromNames(model, {{"left_hip", "right_hip"}, {"right_hip", "back"}}, {}),
               dircon::ArgumentError);
  EXPECT_THROW(MirrorMap::fromNames(model, {{"left_hip", "nope"}}, {}), dircon::ArgumentError);

  // x_0 = M x_end + forward translation: the periodicity rows vanish; any
  // other change of x_0 does not.
  Transcription tr(model, dircon::testing::bipedStepModes(model), {});
  addPeriodicity(tr, M, {"base_x"});
  const Binding& periodic = tr.problem().constraints().back();
  ASSERT_EQ(periodic.label, "periodicity");
  Eigen::VectorXd z = tr.problem().initialGuess();
  const ModeLayout& last = tr.layout(2);
  z.segment(last.x[last.K - 1], model.nx()) = x;
  Eigen::VectorXd x0 = M.apply(x);
  x0(model.jointIndex("base_x")) -= 0.4;  // a stride behind
  z.segment(tr.layout(0).x[0], model.nx()) = x0;
  Eigen::VectorXd g;
  tr.problem().constraints(z, g);
  EXPECT_LT(g.segment(periodic.row_start, periodic.term->rows()).cwiseAbs().maxCoeff(), 1e-15);
  z(tr.layout(0).x[0] + model.nq() + c) += 1e-3;  // the back's velocity
  tr.problem().constraints(z, g);
  EXPECT_NEAR(g.segment(periodic.row_start, periodic.term->rows()).cwiseAbs().maxCoeff(), 1e-3, 1e-12);
}

/// Numerical rank of the equality rows of the problem's constraint Jacobian at z.
int equalityRank(const Problem& p, const Eigen::VectorXd& z, int* rows) {
  const Eigen::MatrixXd J = dircon::testing::denseJacobian(p, z);
  const Eigen::VectorXd lo = p.constraintLower(), hi = p.constraintUpper();
  std::vector<int> eq;
  for (int i = 0; i < p.numConstraints(); ++i)
    if (lo(i) == hi(i)) eq.push_back(i);
  Eigen::MatrixXd Je(eq.size(), J.cols());
  for (size_t i = 0; i < eq.size(); ++i) Je.row(i) = J.row(eq[i]);
  *rows = static_cast<int>(eq.size());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Je);
  const Eigen::VectorXd& s = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < s.size(); ++i) rank += s(i) > 1e-9 * s(0);
  return rank;
}

TEST(Hybrid, PeriodicWalkingCycleHasIndependentEqualities) {
  // Double support -> single -> double support, periodic with mirroring: the
  // feet's normal rows and J v at x_0 follow from periodicity and the same
  // rows at x_end. Imposing all 19 periodicity rows made 10 equality rows
  // dependent (rank 295 of 305 at the seed), so Ipopt's KKT matrix was singular.
  const mb::Model model = planarBiped();
  Transcription tr(model, dircon::testing::bipedStepModes(model), {});
  int rows_before = 0;
  const Eigen::VectorXd z0 = tr.problem().initialGuess();
  ASSERT_EQ(equalityRank(tr.problem(), z0, &rows_before), rows_before);
  addPeriodicity(tr, *model.mirror, {"base_x"});
  seedNominalGuess(tr, 3, 1.0, nullptr);
  int rows = 0;
  const int rank = equalityRank(tr.problem(), tr.problem().initialGuess(), &rows);
  EXPECT_EQ(rank, rows) << "dependent equality rows after addPeriodicity";
  EXPECT_EQ(rows - rows_before, 2 * model.nq() - 1 - 10) << "periodicity rows kept";
  // From double support to left single support: only the right foot at x_0
  // mirrors a foot held at x_end (the left stance foot): its 2 normal rows and
  // the 3 rows of its J v are implied, the left foot's are not.
  auto modes = dircon::testing::bipedStepModes(model);
  modes.pop_back();
  Transcription open_cycle(model, modes, {});
  int open_before = 0, open_rows = 0;
  equalityRank(open_cycle.problem(), open_cycle.problem().initialGuess(), &open_before);
  addPeriodicity(open_cycle, *model.mirror, {"base_x"});
  EXPECT_EQ(equalityRank(open_cycle.problem(), open_cycle.problem().initialGuess(), &open_rows), open_rows);
  EXPECT_EQ(open_rows - open_before, 2 * model.nq() - 1 - 5);
}

TEST(Hybrid, WalkingCycleHasSlackOnIndependentRowsAndExactDerivatives) {
  // DIRCON's λ̄, γ̄ live on the independent rows of each mode (collocation_defect.h):
  // a flat foot's toe and heel x rows coincide at the nominal pose, so double
  // support holds 6 of 8 rows and single support 3 of 4. The exact sparse
  // Jacobian of the whole walking NLP (reduced defects, periodicity, speed
  // bound, clearance, guards, impact map) and the cost gradient (effort,
  // acceleration term, force regularisation with λ̄ on the selected rows)
  // against central differences.
  // The problem users run (experiments/planar_biped_walk.yaml), single support on 4 knots.
  dircon::experiment::TrajectoryProblem walk = planarWalk();
  walk.modes[1].num_knots = 4;
  const mb::Model& model = walk.model;
  auto tr = dircon::experiment::buildTranscription(walk, Method::kDircon);
  tr->addForceRegularization(1e-3);
  EXPECT_EQ(tr->layout(0).numSlack(), 6);
  EXPECT_EQ(tr->layout(1).numSlack(), 3);
  EXPECT_EQ(tr->layout(0).slack_rows, tr->layout(0).selected_rows);
  {
    TranscriptionOptions all_rows = walk.options;
    all_rows.slack_on_independent_rows = false;
    Transcription full(model, walk.modes, all_rows);
    EXPECT_EQ(full.layout(0).numSlack(), 8);
  }
  seedNominalGuess(*tr, 5, 1.0, &std::cout);
  const Problem& p = tr->problem();
  Eigen::VectorXd z = dircon::testing::randomPoint(p, 5, 0.02);
  // Time steps at their guesses: noise of 0.02 on h ~ 0.03 would bring the
  // 1/h² terms near a pole, where central differences themselves fail.
  for (int j = 0; j < tr->numModes(); ++j) z(tr->layout(j).h) = p.initialGuess()(tr->layout(j).h);
  const auto m = dircon::testing::compareWithCentralDifferences(p, z, dircon::testing::denseJacobian(p, z));
  EXPECT_LT(m.worst, 1e-6) << "worst at " << m.where;
  Eigen::VectorXd grad;
  p.costGradient(z, grad);
  double worst = 0.0;
  for (int j = 0; j < z.size(); ++j) {
    Eigen::VectorXd zp = z, zm = z;
    zp(j) += 1e-6;
    zm(j) -= 1e-6;
    const double fd = (p.cost(zp) - p.cost(zm)) / 2e-6;
    worst = std::max(worst, std::abs(fd - grad(j)) / (1.0 + std::abs(fd)));
  }
  EXPECT_LT(worst, 1e-6);
  // The extracted λ̄, γ̄ are scattered into all d rows, zero off the selected ones.
  Eigen::VectorXd zs = z;
  const ModeLayout& L = tr->layout(1);
  for (int i = 0; i < L.numSlack(); ++i) zs(L.gamma_c[0] + i) = 1.0 + i;
  const ModeTrajectory T = tr->extract(1, zs);
  ASSERT_EQ(T.gamma_c.rows(), L.d);
  for (int r = 0; r < L.d; ++r) {
    const auto it = std::find(L.slack_rows.begin(), L.slack_rows.end(), r);
    EXPECT_EQ(T.gamma_c(r, 0), it == L.slack_rows.end() ? 0.0 : 1.0 + (it - L.slack_rows.begin())) << "row " << r;
  }
}

TEST(Hybrid, PlanarWalkingCycleConvergesFromTheNominalSeedAndIsPeriodic) {
  // Paper §IV-A: double support -> left single support -> double support,
  // periodic with the mirror map, average speed >= 0.3 m/s, seeded with the
  // home pose and white-noise inputs (§V). The problem users run
  // (experiments/planar_biped_walk.yaml, quick tier) without the guards of
  // issue 18 (collocation points, speed limits): with them its optima fail
  // the manifold check between the knots (the tier's baseline).
  dircon::experiment::TrajectoryProblem walk = planarWalk();
  walk.options.collocation_guards = false;
  walk.options.velocity_limits = false;
  const mb::Model& model = walk.model;
  auto tr = dircon::experiment::buildTranscription(walk, Method::kDircon);
  seedNominalGuess(*tr, kWalkSeed, walk.input_amplitude, &std::cout);
  IpoptOptions ipopt = walk.ipopt;
  // max_iter (3000) bounds the solve; the CPU limit is only a safety net far
  // above it, so the asserted outcome does not depend on the machine's load.
  ipopt.max_cpu_time = 3600.0;
  ManifoldCheck check;
  const SolveResult r = solveAndCheck(*tr, ipopt, {}, &check);
  std::cout << toString(r.status) << ", " << r.iterations << " iterations, violation " << r.max_violation << ", "
            << r.cpu_total << " s CPU\n";
  ASSERT_EQ(r.status, SolverStatus::kSolved) << r.message;
  EXPECT_LE(r.max_violation, 1e-6) << r.worst_constraint;
  EXPECT_TRUE(check.knots_ok() && check.between_ok()) << check.summary();
  const ModeTrajectory first = tr->extract(0, r.z), last = tr->extract(2, r.z);
  const Eigen::VectorXd x0 = first.x.col(0), x_end = last.x.col(last.x.cols() - 1);
  Eigen::VectorXd mirrored = model.mirror->apply(x_end);
  const int bx = model.jointIndex("base_x");
  const double stride = x_end(bx) - x0(bx);
  mirrored(bx) = x0(bx);
  EXPECT_LT((x0 - mirrored).cwiseAbs().maxCoeff(), 1e-6) << "x_0 is not the mirrored end state";
  double duration = 0.0;
  for (int j = 0; j < tr->numModes(); ++j) duration += tr->extract(j, r.z).t.tail(1)(0);
  EXPECT_GE(stride, *walk.min_average_speed * duration - 1e-6);
  EXPECT_GT(stride, 0.05);
  // The swing foot lands in front of the stance foot.
  mb::Data<double> data(model);
  mb::forwardKinematics(model, data, Eigen::VectorXd(x_end.head(model.nq())));
  const double right = mb::pointPosition(data, model.contacts[model.contactIndex("right_heel")]).x();
  const double left = mb::pointPosition(data, model.contacts[model.contactIndex("left_heel")]).x();
  EXPECT_GT(right, left + 0.05);
}

TEST(Hybrid, ContactRowsLeftOutAsDependentBeforeAJumpDoNotSlideAfterIt) {
  // biped3d: left flat foot -> right heel + left toe -> right flat foot. A
  // flat foot's 12 corner rows have rank 6 and a heel line's 6 rank 5, so
  // the right heel's rows held in the strike mode are not all of those that
  // the right flat foot selects. A row whose anchor is new after the jump
  // must be held at the first knot, else the foot may slide to the new
  // anchor by the second knot. Here every knot after the first of each
  // mode j >= 1 is the home pose moved 0.1 m forward, with the mode's new
  // anchors moved along: some position row of the mode must object (before
  // the fix: right_flat's rows all vanished).
  // The modes of experiments/biped3d_walk.yaml, 3 knots each.
  dircon::experiment::TrajectoryProblem walk = dircon::testing::paperProblem("biped3d_walk");
  for (ModeSpec& m : walk.modes) m.num_knots = 3;
  const mb::Model& model = walk.model;
  Transcription tr(model, walk.modes, {});
  const Problem& p = tr.problem();
  for (int j = 1; j < tr.numModes(); ++j) {
    Eigen::VectorXd z = p.initialGuess();
    const ModeLayout& L = tr.layout(j);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(model.nx());
    x.head(model.nq()) = model.q_home;
    x(model.jointIndex("base_x")) += 0.1;
    for (int k = 1; k < L.K; ++k) z.segment(L.x[k], model.nx()) = x;
    const auto& before = tr.layout(j - 1).anchor_vars;
    // The mode's new x anchors (tangential targets on a contact's x slot) move with the robot.
    const int loop_rows = mb::constraintRows(model, mb::ConstraintSet{{}, true});
    for (const RowTarget& t : L.targets)
      if (t.anchor >= 0 && (t.row - loop_rows) % model.pointDim() == 0 &&
          std::find(before.begin(), before.end(), L.anchor_vars[t.anchor]) == before.end())
        z(L.anchor_vars[t.anchor]) = p.initialGuess()(L.anchor_vars[t.anchor]) + 0.1;
    double worst = 0.0;
    Eigen::VectorXd g;
    p.constraints(z, g);
    const std::string prefix = tr.modeSpec(j).name + ".manifold_position";
    for (const Binding& b : p.constraints())
      if (b.label.rfind(prefix, 0) == 0)
        worst = std::max(worst, g.segment(b.row_start, b.term->rows()).cwiseAbs().maxCoeff());
    EXPECT_NEAR(worst, 0.1, 1e-9) << "mode " << tr.modeSpec(j).name << ": its contacts can slide";
  }
}

TEST(Hybrid, GuessFromAnotherMethodsPlanSeedsTheSameLanding) {
  // seedFromPlan: backward Euler seeded from DIRCON's solved landing (the
  // same modes and knots) starts at DIRCON's knots, time steps and impulse,
  // and solves; a plan of other modes is refused naming them.
  const mb::Model model = dircon::testing::boxWithLeg();
  auto make = [&](Method method, int knots) { return boxLanding(model, method, knots); };
  IpoptOptions ipopt;
  ipopt.limited_memory_max_history = 20;
  auto dircon = make(Method::kDircon, 6);
  seedNominalGuess(*dircon, 1, 5.0, nullptr);
  const SolveResult solved = solveAndCheck(*dircon, ipopt);
  ASSERT_TRUE(isSuccess(solved.status)) << solved.message;
  const dircon::trajectory::Trajectory plan = planTrajectory(*dircon, solved.z);

  auto be = make(Method::kBackwardEuler, 6);
  std::ostringstream log;
  seedFromPlan(*be, plan, 7, 0.0, &log);
  EXPECT_NE(log.str().find("from a plan"), std::string::npos);
  const Eigen::VectorXd& guess = be->problem().initialGuess();
  for (int j = 0; j < 2; ++j) {
    const ModeTrajectory want = dircon->extract(j, solved.z), got = be->extract(j, guess);
    EXPECT_NEAR(got.h, want.h, 1e-12) << "mode " << j;
    EXPECT_LT((got.x - want.x).cwiseAbs().maxCoeff(), 1e-9) << "mode " << j;
    EXPECT_LT((got.u - want.u).cwiseAbs().maxCoeff(), 1e-9) << "mode " << j;
    if (want.lambda.size()) {
      EXPECT_LT((got.lambda - want.lambda).cwiseAbs().maxCoeff(), 1e-9) << "mode " << j;
    }
  }
  EXPECT_LT((be->impulse(0, guess) - dircon->impulse(0, solved.z)).cwiseAbs().maxCoeff(), 1e-12);
  auto noisy = make(Method::kBackwardEuler, 6);
  seedFromPlan(*noisy, plan, 7, 1.0, nullptr);
  const ModeLayout& L = be->layout(1);
  EXPECT_NE(noisy->problem().initialGuess()(L.u[2]), guess(L.u[2]));  // inputs + white noise
  EXPECT_EQ(noisy->problem().initialGuess()(L.x[2] + 1), guess(L.x[2] + 1));
  ipopt.tol = 1e-6;  // at 1e-8 Ipopt stops at its acceptable level (177 iterations, violation 2e-12)
  const SolveResult r = solveAndCheck(*be, ipopt);
  std::cout << "backward Euler from DIRCON's plan: " << toString(r.status) << ", " << r.iterations << " iterations\n";
  ASSERT_TRUE(isSuccess(r.status)) << r.message;
  EXPECT_NEAR(be->impulse(0, r.z)(1), model.totalMass() * std::sqrt(2.0 * 9.81 * 0.3),
              0.1 * model.totalMass() * std::sqrt(2.0 * 9.81 * 0.3));  // first order (see the landing above)
  // Another mesh is sampled; other modes are refused.
  auto finer = make(Method::kBackwardEuler, 9);
  EXPECT_NO_THROW(seedFromPlan(*finer, plan, 7, 0.0, nullptr));
  EXPECT_NEAR(finer->extract(0, finer->problem().initialGuess()).h * 8, dircon->extract(0, solved.z).h * 5, 1e-12);
  TranscriptionOptions one_mode;
  Transcription flight_only(model, {dircon::testing::footDropModes(6)[0]}, one_mode);
  EXPECT_THROW(seedFromPlan(flight_only, plan, 7, 0.0, nullptr), dircon::ArgumentError);
  EXPECT_THROW(seedFromPlan(*finer, plan, 7, -1.0, nullptr), dircon::ArgumentError);
}

TEST(Hybrid, VariableScalingSolvesTheSameLanding) {
  // IpoptOptions::variable_scaling (Transcription::variableScaling): Ipopt
  // iterates on scaled forces and inputs; the solution is the same landing.
  const mb::Model model = dircon::testing::boxWithLeg();
  Transcription tr(model, dircon::testing::footDropModes(6), TranscriptionOptions{});
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(8);
  x0.head(4) << 0.0, 0.8, 0.0, 0.0;
  tr.fixState(0, 0, x0);
  tr.addEffortCost(Eigen::VectorXd::Ones(model.nu()));
  tr.addForceRegularization(1e-6);
  seedNominalGuess(tr, 1, 5.0, nullptr);
  const Eigen::VectorXd s = tr.variableScaling(1.0 / (model.totalMass() * 9.81), 0.1);
  const ModeLayout& L = tr.layout(1);
  EXPECT_DOUBLE_EQ(s(L.lambda[2]), 1.0 / (model.totalMass() * 9.81));
  EXPECT_DOUBLE_EQ(s(L.lambda_c[0]), 1.0 / (model.totalMass() * 9.81));
  EXPECT_DOUBLE_EQ(s(tr.jump(0).impulse), 1.0 / (model.totalMass() * 9.81));
  EXPECT_DOUBLE_EQ(s(L.u[1]), 0.1);
  EXPECT_DOUBLE_EQ(s(L.x[1]), 1.0);
  EXPECT_THROW(tr.variableScaling(0.0, 1.0), dircon::ArgumentError);
  EXPECT_THROW(tr.variableScaling(1.0, std::nan("")), dircon::ArgumentError);
  IpoptOptions ipopt;
  ipopt.limited_memory_max_history = 20;
  ipopt.variable_scaling = s;
  const SolveResult r = solveAndCheck(tr, ipopt);
  ASSERT_TRUE(isSuccess(r.status)) << r.message;
  EXPECT_NEAR(tr.impulse(0, r.z)(1), model.totalMass() * std::sqrt(2.0 * 9.81 * 0.3), 1e-4);
  ipopt.variable_scaling = Eigen::VectorXd::Ones(3);  // wrong size
  EXPECT_EQ(solveWithIpopt(tr.problem(), ipopt).status, SolverStatus::kInvalidProblem);
  ipopt.variable_scaling = -s;
  EXPECT_EQ(solveWithIpopt(tr.problem(), ipopt).status, SolverStatus::kInvalidProblem);
}

/// Rank and count of the equality rows of p's Jacobian at z over the free
/// variables only (lower < upper: Ipopt takes fixed ones out as parameters).
std::pair<int, int> freeEqualityRank(const Problem& p, const Eigen::VectorXd& z) {
  const Eigen::MatrixXd J = dircon::testing::denseJacobian(p, z);
  const Eigen::VectorXd lo = p.constraintLower(), hi = p.constraintUpper();
  std::vector<int> eq, free;
  for (int i = 0; i < p.numConstraints(); ++i)
    if (lo(i) == hi(i)) eq.push_back(i);
  for (int i = 0; i < p.numVariables(); ++i)
    if (p.variableLower()(i) < p.variableUpper()(i)) free.push_back(i);
  Eigen::MatrixXd Je(eq.size(), free.size());
  for (size_t r = 0; r < eq.size(); ++r)
    for (size_t c = 0; c < free.size(); ++c) Je(r, c) = J(eq[r], free[c]);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Je);
  const Eigen::VectorXd& s = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < s.size(); ++i) rank += s(i) > 1e-9 * s(0);
  return {rank, static_cast<int>(eq.size())};
}

TEST(Hybrid, FixedInitialStateKeepsTheEqualitiesIndependent) {
  // A first state fixed from another plan (a halt from mid-swing): pinning it
  // by bounds (fixState) leaves φ's normal rows and ψ = J v at that knot with
  // zero gradient in the free variables (here 2 + 6 dependent rows of the
  // planar biped in double support); TranscriptionOptions::initial_state
  // imposes only the rows defining the anchors there and checks the rest.
  const mb::Model model = planarBiped();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.nx());
  x.head(model.nq()) = model.q_home;
  x(model.jointIndex("base_x")) = 0.3;
  Transcription pinned(model, dircon::testing::bipedStepModes(model), {});
  pinned.fixState(0, 0, x);
  const auto [rank_pinned, rows_pinned] = freeEqualityRank(pinned.problem(), pinned.problem().initialGuess());
  EXPECT_LT(rank_pinned, rows_pinned);
  TranscriptionOptions options;
  options.initial_state = x;
  Transcription fixed(model, dircon::testing::bipedStepModes(model), options);
  const Eigen::VectorXd z = fixed.problem().initialGuess();
  EXPECT_EQ(z.segment(fixed.layout(0).x[0], model.nx()), x);
  EXPECT_EQ(fixed.problem().variableLower().segment(fixed.layout(0).x[0], model.nx()), x);
  const auto [rank, rows] = freeEqualityRank(fixed.problem(), z);
  EXPECT_EQ(rank, rows);
  EXPECT_EQ(rows_pinned - rows, rows_pinned - rank_pinned) << "only the dependent rows are left out";
  // Off the first mode's manifold: refused, naming the option.
  options.initial_state(model.jointIndex("base_z")) += 0.01;
  try {
    Transcription bad(model, dircon::testing::bipedStepModes(model), options);
    ADD_FAILURE() << "expected ArgumentError";
  } catch (const dircon::ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("initial_state"), std::string::npos) << e.what();
  }
  options.initial_state = x;
  options.initial_state(model.nq() + model.jointIndex("base_x")) = 0.5;  // the feet would slide
  EXPECT_THROW(Transcription(model, dircon::testing::bipedStepModes(model), options), dircon::ArgumentError);
  options.initial_state = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(Transcription(model, dircon::testing::bipedStepModes(model), options), dircon::ArgumentError);
}
