// Google Benchmark of the DIRCON NLP callbacks (issue: constraint values,
// sparse Jacobian, cost gradient) for planar_biped and biped3d in one
// contact mode with 20 knots; the Jacobian and the time per Ipopt iteration
// against N and the robot (the scaling table); full solves (planar_biped: a
// converging periodic walking step; biped3d: 200 iterations) with the measured
// split of their CPU time between our callbacks, MUMPS and the rest of Ipopt
// (reported as counters; see bench/README.md).
#include <benchmark/benchmark.h>

#include <dlfcn.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "bench_context.h"
#include "transcription_fixture.h"
#include "common/cpu_time.h"
#include "transcription/initial_guess.h"
#include "nlp/ipopt_solver.h"
#include "transcription/transcription.h"
#include "experiment/trajectory_config.h"

namespace {
using dircon::threadCpuSeconds;
double g_mumps_cpu_seconds = 0.0;  ///< CPU time inside MUMPS since the last reset
}  // namespace

/// The linear solver's share of a solve, measured: this program defines
/// dmumps_c, MUMPS's C entry point and the only MUMPS function Ipopt calls
/// (analysis, factorisation and solves, with the BLAS they use), so the
/// dynamic linker binds Ipopt's calls here; it times them and forwards to
/// the library's dmumps_c. (Ipopt 3.11's own timing statistics attribute only
/// part of the MUMPS time to its linear-system tasks.)
extern "C" void dmumps_c(void* id) {
  using Entry = void (*)(void*);
  static const Entry library = reinterpret_cast<Entry>(::dlsym(RTLD_NEXT, "dmumps_c"));
  if (!library) {
    std::fprintf(stderr, "bench_dircon: dmumps_c not found in the loaded libraries\n");
    std::abort();
  }
  const double t0 = threadCpuSeconds();
  library(id);
  g_mumps_cpu_seconds += threadCpuSeconds() - t0;
}

namespace {
using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;

using Fixture = dircon::bench::TranscriptionFixture;

/// One stance mode, `knots` knots (20 by default), effort + acceleration
/// costs, at a seeded random point near the home pose.
Fixture& fixture(const std::string& robot, int knots = 20) {
  const auto stance = [&](const mb::Model& model, ModeSpec& mode) {
    if (robot == "biped3d") {
      for (const auto& c : model.contacts)
        if (c.name.rfind("left", 0) == 0) mode.contacts.push_back(c.name);  // left foot: 4 corners
    } else if (robot == "planar_biped") {
      mode.contacts = {"left_toe", "left_heel"};
    }  // pendulum: swinging freely, no contact
    mode.num_knots = knots;
    mode.h = 0.03;
    mode.q_nominal = model.q_home;
    for (const auto& c : mode.contacts) mode.friction[c] = {0.8, FrictionModel::kCone, 4};
  };
  return dircon::bench::transcriptionFixture(std::make_pair(robot, knots), robot, stance, {1e-4, 0.02, false});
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

/// The sparse Jacobian of `robot`'s mode with `knots` knots at a fixed z
/// (warm cache). Counter us_per_knot should stay flat in N: one Jacobian must
/// cost O(N) (the per-knot dynamics cache used to scan all N slots per look-up).
void jacobianScaling(benchmark::State& state, const std::string& robot, int knots) {
  auto& f = fixture(robot, knots);
  Eigen::VectorXd vals;
  for (auto _ : state) {
    f.tr->problem().jacobianValues(f.z, vals);
    benchmark::DoNotOptimize(vals.data());
  }
  state.SetLabel(robot);
  state.counters["knots"] = knots;
  state.counters["us_per_knot"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * knots * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// planar_biped up to 5 120 knots.
void BM_JacobianScaling(benchmark::State& state) {
  jacobianScaling(state, "planar_biped", static_cast<int>(state.range(0)));
}

/// The scaling table of bench/README.md: args robot index (0 pendulum,
/// 1 planar_biped, 2 biped3d) and N.
const std::vector<std::string> kScalingRobots = {"pendulum", "planar_biped", "biped3d"};

void BM_JacobianScalingRobot(benchmark::State& state) {
  jacobianScaling(state, kScalingRobots.at(state.range(0)), static_cast<int>(state.range(1)));
}

/// Solves `problem` and sets the counters of the solve: status, iterations
/// and the measured split of its CPU time between our callbacks
/// (SolveResult::cpu_callbacks), MUMPS (dmumps_c above) and the rest of
/// Ipopt, plus the wall-clock totals.
void solveAndCount(benchmark::State& state, const Problem& problem, const IpoptOptions& o) {
  g_mumps_cpu_seconds = 0.0;
  const SolveResult r = solveWithIpopt(problem, o);
  const double mumps = g_mumps_cpu_seconds;
  state.counters["status_solved"] = isSuccess(r.status, true) ? 1 : 0;
  state.counters["iterations"] = r.iterations;
  state.counters["total_s"] = r.seconds_total;
  state.counters["callbacks_s"] = r.seconds_callbacks;
  state.counters["cpu_total_s"] = r.cpu_total;
  state.counters["cpu_callbacks_s"] = r.cpu_callbacks;
  state.counters["cpu_linear_solver_s"] = mumps;
  state.counters["callback_fraction"] = r.cpu_callbacks / r.cpu_total;
  state.counters["linear_solver_fraction"] = mumps / r.cpu_total;
  state.counters["ipopt_rest_fraction"] = (r.cpu_total - r.cpu_callbacks - mumps) / r.cpu_total;
  state.counters["ms_per_iteration"] = 1e3 * r.cpu_total / std::max(1, r.iterations);
}

/// A full solve of a well-posed problem: one periodic planar walking step,
/// the quick tier of experiments/planar_biped_walk.yaml as `dircon run`
/// parses it (experiment::loadTrajectoryProblem), from the §V seed (home pose,
/// white-noise inputs, seed 2, printed) with the config's solver settings
/// (counter status_solved: Ipopt's "Solve_Succeeded").
void BM_FullSolvePlanarWalk(benchmark::State& state) {
  static const dircon::experiment::TrajectoryProblem walk = dircon::experiment::loadTrajectoryProblem(
      std::string(DIRCON_SOURCE_DIR) + "/experiments/planar_biped_walk.yaml", "quick");
  for (auto _ : state) {
    state.PauseTiming();
    auto tr = dircon::experiment::buildTranscription(walk, Method::kDircon);
    seedNominalGuess(*tr, 2, walk.input_amplitude, &std::cout);
    state.ResumeTiming();
    IpoptOptions o = walk.ipopt;
    solveAndCount(state, tr->problem(), o);
  }
}

/// biped3d: one stance mode from the home pose (standing still is
/// feasible), 200 iterations at most (not a converging problem; its
/// walking step belongs to experiments/biped3d_walk.yaml).
void BM_FullSolve(benchmark::State& state, const std::string& robot) {
  auto& f = fixture(robot);
  for (auto _ : state) {
    IpoptOptions o;
    o.max_iter = 200;
    o.tol = 1e-6;
    solveAndCount(state, f.tr->problem(), o);
  }
}

/// CPU time per Ipopt iteration against N and the robot: 30 iterations of
/// the same problem (args as BM_JacobianScalingRobot). Counter
/// ms_per_iteration should grow linearly in N.
void BM_IterationScaling(benchmark::State& state) {
  const std::string& robot = kScalingRobots.at(state.range(0));
  auto& f = fixture(robot, static_cast<int>(state.range(1)));
  for (auto _ : state) {
    IpoptOptions o;
    o.max_iter = 30;
    o.tol = 1e-6;
    solveAndCount(state, f.tr->problem(), o);
  }
  state.SetLabel(robot);
  state.counters["knots"] = static_cast<double>(state.range(1));
}

}  // namespace

BENCHMARK_CAPTURE(BM_ConstraintValues, planar_biped, std::string("planar_biped"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SparseJacobian, planar_biped, std::string("planar_biped"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CostGradient, planar_biped, std::string("planar_biped"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ConstraintValues, biped3d, std::string("biped3d"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SparseJacobian, biped3d, std::string("biped3d"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CostGradient, biped3d, std::string("biped3d"))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JacobianScaling)->Arg(20)->Arg(80)->Arg(320)->Arg(1280)->Arg(5120)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JacobianScalingRobot)
    ->ArgsProduct({{0, 1, 2}, {20, 40, 80}})
    ->ArgNames({"robot", "N"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IterationScaling)
    ->ArgsProduct({{0, 1, 2}, {20, 40, 80}})
    ->ArgNames({"robot", "N"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK(BM_FullSolvePlanarWalk)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_FullSolve, biped3d, std::string("biped3d"))->Unit(benchmark::kSecond)->Iterations(1);

DIRCON_BENCHMARK_MAIN()
