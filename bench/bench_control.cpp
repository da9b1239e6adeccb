// Google Benchmark of one step of the QP controller (src/control, paper
// §III-C, eq. 24): kinematics and dynamics at the state, the mode choice,
// S(t) and the plan's point, the QP built and solved (warm started from the
// previous step's active set, or cold).
//
// Robots standing in their home pose with every foot contact on the ground
// (planar_biped: toes and heels, 4 contacts, J rank 6 of 8; biped3d: the 8
// sole corners, rank 12 of 24), on a static plan of 0.5 s (the
// least-norm equilibrium u₀, λ₀ of C(q, 0) = B u + Jᵀλ;
// tests/control/standing_plan.h) with its constrained
// TVLQR (paper weights: planar 100 / 1, biped3d 200 / 1.5, R = 0.01). No
// walking plan exists yet, so this is the standing linearisation the issue
// allows. The controller is stepped at 1 kHz times along a fixed sequence
// of 64 seeded random state errors (a random walk decaying by 0.9 per step
// with steps uniform in ±1e-4 rad or m on positions and ±1e-3 on
// velocities, as consecutive samples of a perturbed run).
// Forms (src/control/qp_controller.h): "reduced" (the default; v̇ and the
// loop forces eliminated) and "full" (all of z, augmented Hessian).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>
#include <random>

#include "bench_context.h"
#include "../tests/control/standing_plan.h"
#include "control/qp_controller.h"
#include "lqr/tvlqr.h"

namespace {

using namespace dircon;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr std::uint64_t kSeed = 20261215;
constexpr int kStates = 64;
constexpr double kPlanDuration = 0.5;

struct Standing {
  multibody::Model model;
  std::unique_ptr<trajectory::Trajectory> plan;
  lqr::LqrWeights weights;
  std::vector<lqr::TvlqrSolution> lqr;
  std::vector<VectorXd> states;  ///< the perturbed states, one per 1 ms
};

const Standing& standing(const std::string& robot) {
  static std::map<std::string, std::unique_ptr<Standing>> cache;
  auto& slot = cache[robot];
  if (slot) return *slot;
  slot = std::make_unique<Standing>();
  Standing& s = *slot;
  s.model = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + robot + "/model.yaml");
  const multibody::Model& m = s.model;
  const int n = m.nq();
  const std::vector<std::string> contacts = control_testing::allContacts(m);
  VectorXd u0;
  s.plan = std::make_unique<trajectory::Trajectory>(control_testing::standingPlan(m, contacts, kPlanDuration, &u0));
  const VectorXd q = m.q_home;
  s.weights = m.planar() ? lqr::LqrWeights::paperPlanar(n, m.nu()) : lqr::LqrWeights::paperBiped3d(n, m.nu());
  lqr::TvlqrOptions o;
  o.weights = s.weights;
  s.lqr.push_back(lqr::solveConstrainedTvlqr(m, *s.plan, 0, o));
  if (!s.lqr[0].ok()) {
    std::fprintf(stderr, "bench_control: TVLQR of %s failed: %s\n", robot.c_str(), s.lqr[0].message.c_str());
    std::abort();
  }
  const std::uint64_t seed = kSeed + n;
  std::printf("bench_control: %s standing, %d contacts, equilibrium |u0| %.3g, seed %llu\n", robot.c_str(),
              static_cast<int>(contacts.size()), u0.cwiseAbs().maxCoeff(), static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  VectorXd dq = VectorXd::Zero(n), dv = VectorXd::Zero(n);
  for (int k = 0; k < kStates; ++k) {
    for (int i = 0; i < n; ++i) {
      dq(i) = 0.9 * dq(i) + 1e-4 * uni(rng);
      dv(i) = 0.9 * dv(i) + 1e-3 * uni(rng);
    }
    VectorXd x(2 * n);
    x << q + dq, dv;
    s.states.push_back(x);
  }
  return s;
}

void BM_ControlStep(benchmark::State& state, const std::string& robot, bool warm, bool reduced) {
  const Standing& s = standing(robot);
  control::QpControllerOptions o;
  o.warm_start = warm;
  o.eliminate_dynamics = reduced;
  // The random state errors lift a contact by up to ~1e-3 m: a generous
  // touch tolerance keeps every sole point in the QP (a standing robot).
  o.contact_gap_tolerance = 1e-2;
  o.separation_velocity = 1.0;
  control::QpController ctl(s.model, *s.plan, s.lqr, s.weights, o);
  long k = 0, iterations = 0, warm_steps = 0;
  int variables = 0, contacts = 0;
  for (auto _ : state) {
    const double t = 1e-3 * static_cast<double>(k % 400);
    const control::ControlStep step = ctl.step(t, s.states[k % kStates]);
    if (!step.ok()) {
      state.SkipWithError(step.message.c_str());
      break;
    }
    iterations += step.qp_iterations;
    warm_steps += step.warm_started;
    variables = ctl.lastSolverProblem().numVariables();
    contacts = static_cast<int>(step.contacts.size());
    ++k;
  }
  state.counters["qp_vars"] = variables;
  state.counters["contacts"] = contacts;
  state.counters["qp_iters"] = k > 0 ? static_cast<double>(iterations) / k : 0.0;
  state.counters["warm_frac"] = k > 0 ? static_cast<double>(warm_steps) / k : 0.0;
}

BENCHMARK_CAPTURE(BM_ControlStep, planar_biped_reduced_warm, std::string("planar_biped"), true, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControlStep, planar_biped_reduced_cold, std::string("planar_biped"), false, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControlStep, planar_biped_full_warm, std::string("planar_biped"), true, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControlStep, planar_biped_full_cold, std::string("planar_biped"), false, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControlStep, biped3d_reduced_warm, std::string("biped3d"), true, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControlStep, biped3d_reduced_cold, std::string("biped3d"), false, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControlStep, biped3d_full_warm, std::string("biped3d"), true, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControlStep, biped3d_full_cold, std::string("biped3d"), false, false)->Unit(benchmark::kMicrosecond);

}  // namespace

DIRCON_BENCHMARK_MAIN();
