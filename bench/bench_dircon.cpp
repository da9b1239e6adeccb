// Google Benchmark of the DIRCON NLP callbacks (issue: constraint values,
// sparse Jacobian, cost gradient) for planar_biped and biped3d in one
// contact mode with 20 knots, and one full solve with the split between our
// callbacks and Ipopt itself (reported as counters).
#include <benchmark/benchmark.h>

#include <random>

#include "dircon/ipopt_solver.h"
#include "dircon/transcription.h"

namespace {
using namespace dircon::transcription;
namespace mb = dircon::multibody;

struct Fixture {
  mb::Model model;
  std::unique_ptr<Transcription> tr;
  Eigen::VectorXd z;
};

/// One stance mode, `knots` knots (20 by default), effort + acceleration
/// costs, at a seeded random point near the home pose.
Fixture& fixture(const std::string& robot, int knots = 20) {
  static std::map<std::pair<std::string, int>, std::unique_ptr<Fixture>> cache;
  auto& f = cache[{robot, knots}];
  if (f) return *f;
  f = std::make_unique<Fixture>();
  f->model = mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + robot + "/model.yaml");
  ModeSpec mode;
  if (robot == "biped3d") {
    for (const auto& c : f->model.contacts)
      if (c.name.rfind("left", 0) == 0) mode.contacts.push_back(c.name);  // left foot: 4 corners
  } else {
    mode.contacts = {"left_toe", "left_heel"};
  }
  mode.num_knots = knots;
  mode.h = 0.03;
  mode.q_nominal = f->model.q_home;
  for (const auto& c : mode.contacts) mode.friction[c] = {0.8, FrictionModel::kCone, 4};
  f->tr = std::make_unique<Transcription>(f->model, std::vector<ModeSpec>{mode}, TranscriptionOptions{});
  f->tr->addEffortCost(Eigen::VectorXd::Ones(f->model.nu()));
  f->tr->addAccelerationCost(1e-4);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.02);
  f->z = f->tr->problem().initialGuess();
  for (int i = 0; i < f->z.size(); ++i) f->z(i) += noise(rng);
  return *f;
}

void BM_ConstraintValues(benchmark::State& state, const std::string& robot) {
  auto& f = fixture(robot);
  Eigen::VectorXd g;
  for (auto _ : state) {
    f.tr->problem().constraints(f.z, g);
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["rows"] = f.tr->problem().numConstraints();
}

void BM_SparseJacobian(benchmark::State& state, const std::string& robot) {
  auto& f = fixture(robot);
  Eigen::VectorXd vals;
  for (auto _ : state) {
    f.tr->problem().jacobianValues(f.z, vals);
    benchmark::DoNotOptimize(vals.data());
  }
  state.counters["nnz"] = f.tr->problem().jacobianNonzeros();
  state.counters["vars"] = f.tr->problem().numVariables();
}

void BM_CostGradient(benchmark::State& state, const std::string& robot) {
  auto& f = fixture(robot);
  Eigen::VectorXd grad;
  for (auto _ : state) {
    f.tr->problem().costGradient(f.z, grad);
    benchmark::DoNotOptimize(grad.data());
  }
}

/// The sparse Jacobian against the number of knots (issue: one Jacobian must
/// cost O(N); the per-knot dynamics cache used to scan all N slots per look-up).
/// Counter us_per_knot should stay flat.
void BM_JacobianScaling(benchmark::State& state) {
  const int knots = static_cast<int>(state.range(0));
  auto& f = fixture("planar_biped", knots);
  Eigen::VectorXd vals;
  for (auto _ : state) {
    f.tr->problem().jacobianValues(f.z, vals);
    benchmark::DoNotOptimize(vals.data());
  }
  state.counters["knots"] = knots;
  state.counters["us_per_knot"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * knots * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// A full solve from the home pose (standing still is feasible). Counters:
/// total seconds, seconds in our callbacks, and their fraction.
void BM_FullSolve(benchmark::State& state, const std::string& robot) {
  auto& f = fixture(robot);
  for (auto _ : state) {
    IpoptOptions o;
    o.max_iter = 200;
    o.tol = 1e-6;
    const SolveResult r = solveWithIpopt(f.tr->problem(), o);
    state.counters["status_solved"] = isSuccess(r.status, true) ? 1 : 0;
    state.counters["iterations"] = r.iterations;
    state.counters["total_s"] = r.seconds_total;
    state.counters["callbacks_s"] = r.seconds_callbacks;
    state.counters["callback_fraction"] = r.seconds_callbacks / r.seconds_total;
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_ConstraintValues, planar_biped, std::string("planar_biped"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SparseJacobian, planar_biped, std::string("planar_biped"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CostGradient, planar_biped, std::string("planar_biped"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ConstraintValues, biped3d, std::string("biped3d"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SparseJacobian, biped3d, std::string("biped3d"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CostGradient, biped3d, std::string("biped3d"))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JacobianScaling)->Arg(20)->Arg(80)->Arg(320)->Arg(1280)->Arg(5120)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FullSolve, planar_biped, std::string("planar_biped"))
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_FullSolve, biped3d, std::string("biped3d"))->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
