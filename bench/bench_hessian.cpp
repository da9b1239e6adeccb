// Google Benchmark of the exact Hessian of the Lagrangian (src/dircon/
// hessian.h, issue 7): one evaluation of ∇²L (and, as a counter, of the
// sparse constraint Jacobian) on the convergence experiment's systems (DIRCON, 32
// segments), and the maximal-coordinate swing-up of
// tests/dircon/test_two_coordinates.cpp solved with the exact Hessian and
// with L-BFGS (memory 6, Ipopt's default, and 20). Counters: Ipopt
// iterations, solved (1 only for Solve_Succeeded, not the acceptable level)
// and the Hessian's nonzeros. Tables in README.md ("Known answer: one swing-up").
#include <benchmark/benchmark.h>

#include <ctime>

#include "../tests/dircon/swing_up.h"
#include "dircon/hessian.h"
#include "transcription_fixture.h"

namespace {
using namespace dircon::transcription;
namespace mb = dircon::multibody;

using Fixture = dircon::bench::TranscriptionFixture;

/// A DIRCON mode of `robot` (no contacts: its loops only) with 33 knots, an
/// effort cost and an acceleration cost, at a seeded random point and random
/// multipliers.
Fixture& fixture(const std::string& robot) {
  const auto loops_only = [](const mb::Model&, ModeSpec& mode) {
    mode.num_knots = 33;
    mode.h = 1.0 / 32;
  };
  return dircon::bench::transcriptionFixture(robot, robot, loops_only, {1e-2, 0.05, true});
}

/// One ∇²L; counters: its nonzeros and, for scale, the CPU time of one sparse
/// constraint Jacobian of the same problem (mean of 100, std::clock).
void BM_LagrangianHessian(benchmark::State& state, const std::string& robot) {
  auto& f = fixture(robot);
  const Problem& p = f.tr->problem();
  const LagrangianHessian lag(p);
  Eigen::VectorXd values;
  for (auto _ : state) {
    lag.values(f.z, 1.0, f.lambda, values);
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["nonzeros"] = lag.nonzeros();
  const std::clock_t c0 = std::clock();
  for (int i = 0; i < 100; ++i) p.jacobianValues(f.z, values);
  state.counters["jacobian_cpu_ms"] = 1e3 * double(std::clock() - c0) / CLOCKS_PER_SEC / 100;
}

/// The maximal-coordinate swing-up with N = state.range(0) segments;
/// `memory` 0 is the exact Hessian, otherwise L-BFGS with that many pairs.
void BM_SwingUpMaximal(benchmark::State& state, int memory) {
  const mb::Model model = dircon::testing::pendulumMaximal();
  IpoptOptions io = dircon::testing::swingUpIpoptOptions();
  io.hessian_approximation = memory == 0 ? "exact" : "limited-memory";
  if (memory > 0) io.limited_memory_max_history = memory;
  for (auto _ : state) {
    const auto s = dircon::testing::swingUp(model, true, static_cast<int>(state.range(0)), Method::kDircon, -1, io);
    state.counters["iterations"] = s.solve.iterations;
    state.counters["solved"] = s.solve.status == SolverStatus::kSolved ? 1 : 0;
    state.counters["cost"] = s.solve.cost;
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_LagrangianHessian, pendulum_maximal, std::string("pendulum_maximal"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LagrangianHessian, four_bar, std::string("four_bar"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SwingUpMaximal, exact, 0)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SwingUpMaximal, lbfgs6, 6)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SwingUpMaximal, lbfgs20, 20)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
