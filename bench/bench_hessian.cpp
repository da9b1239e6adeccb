// Google Benchmark of the exact Hessian of the Lagrangian (src/transcription/
// hessian.h, issue 7): one evaluation of ∇²L (and, as a counter, of the
// sparse constraint Jacobian) on the convergence experiment's systems (DIRCON, 32
// segments), and the maximal-coordinate swing-up of
// tests/transcription/test_two_coordinates.cpp solved with the exact Hessian and
// with L-BFGS (memory 6, Ipopt's default, and 20). Counters: Ipopt
// iterations, solved (1 only for Solve_Succeeded, not the acceptable level)
// and the Hessian's nonzeros. Tables in README.md ("Known answer: one swing-up").
// Issue 21: one ∇²L in units of one sparse Jacobian (thread CPU time) on the
// 20-knot stance fixtures of bench_dircon.cpp and the planar walk, its split by
// term kind (per-point composition and the nested AD before it), and the planar
// walk solved with the exact Hessian and with L-BFGS from the same seed
// (bench/README.md, "Exact Hessian by per-point second derivatives").
#include <benchmark/benchmark.h>

#include <ctime>
#include <iostream>
#include <map>

#include "../tests/transcription/swing_up.h"
#include "common/cpu_time.h"
#include "transcription/collocation_defect.h"
#include "transcription/costs.h"
#include "nlp/hessian.h"
#include "transcription/initial_guess.h"
#include "nlp/ipopt_solver.h"
#include "experiment/trajectory_config.h"
#include "transcription_fixture.h"

namespace {
using namespace dircon::nlp;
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

/// The stance fixture of bench_dircon.cpp (one mode, 20 knots, h = 0.03,
/// biped3d: the left foot's four corners, planar_biped: left toe and heel,
/// friction cones, effort + acceleration costs), with seeded multipliers.
Fixture& stanceFixture(const std::string& robot) {
  const auto stance = [&](const mb::Model& model, ModeSpec& mode) {
    if (robot == "biped3d") {
      for (const auto& c : model.contacts)
        if (c.name.rfind("left", 0) == 0) mode.contacts.push_back(c.name);
    } else if (robot == "planar_biped") {
      mode.contacts = {"left_toe", "left_heel"};
    }
    mode.num_knots = 20;
    mode.h = 0.03;
    mode.q_nominal = model.q_home;
    for (const auto& c : mode.contacts) mode.friction[c] = {0.8, FrictionModel::kCone, 4};
  };
  return dircon::bench::transcriptionFixture(robot + "_stance", robot, stance, {1e-4, 0.02, true});
}

/// Mean thread CPU seconds of `f()` over at least `min_seconds` (and 3 calls).
template <class F>
double meanCpuSeconds(const F& f, double min_seconds) {
  const double t0 = dircon::threadCpuSeconds();
  int calls = 0;
  while (calls < 3 || dircon::threadCpuSeconds() - t0 < min_seconds) {
    f();
    ++calls;
  }
  return (dircon::threadCpuSeconds() - t0) / calls;
}

/// One ∇²L of `p` at (z, λ) against one sparse Jacobian at z, both by thread
/// CPU time; counters: nonzeros, hessian_ms, jacobian_ms and their ratio
/// (the issue-21 target: hessian_per_jacobian ≤ 10 on biped3d).
void hessianInJacobians(benchmark::State& state, const Problem& p, const Eigen::VectorXd& z,
                        const Eigen::VectorXd& lambda) {
  const LagrangianHessian lag(p);
  Eigen::VectorXd values, jac;
  for (auto _ : state) {
    lag.values(z, 1.0, lambda, values);
    benchmark::DoNotOptimize(values.data());
  }
  const double t_h = meanCpuSeconds([&] { lag.values(z, 1.0, lambda, values); }, 0.5);
  const double t_j = meanCpuSeconds([&] { p.jacobianValues(z, jac); }, 0.5);
  state.counters["nonzeros"] = lag.nonzeros();
  state.counters["hessian_ms"] = 1e3 * t_h;
  state.counters["jacobian_ms"] = 1e3 * t_j;
  state.counters["hessian_per_jacobian"] = t_h / t_j;
}

void BM_LagrangianHessianStance(benchmark::State& state, const std::string& robot) {
  auto& f = stanceFixture(robot);
  hessianInJacobians(state, f.tr->problem(), f.z, f.lambda);
}

/// Term::hessian, or with `nested` the nested-AD reference (AutoDiffTerm::
/// hessian, the code before issue 21) for the defects and the acceleration cost.
void termHessian(const Term& term, const Eigen::VectorXd& z, const Eigen::VectorXd& w, Eigen::MatrixXd& H,
                 bool nested) {
  if (nested) {
    if (const auto* d = dynamic_cast<const CollocationDefect*>(&term))
      return d->AutoDiffTerm<CollocationDefect>::hessian(z, w, H);
    if (const auto* c = dynamic_cast<const AccelerationCost*>(&term))
      return c->AutoDiffTerm<AccelerationCost>::hessian(z, w, H);
  }
  term.hessian(z, w, H);
}

/// Where one ∇²L of the stance fixture goes: thread CPU ms of every term
/// kind's Hessian blocks (one pass over the bindings, σ = 1), as counters
/// ms_<term name>; `nested`: as before issue 21 (termHessian).
void BM_HessianByTerm(benchmark::State& state, const std::string& robot, bool nested) {
  auto& f = stanceFixture(robot);
  const Problem& p = f.tr->problem();
  std::map<std::string, double> ms;
  Eigen::MatrixXd H;
  for (auto _ : state) {
    ms.clear();
    auto blocks = [&](const std::vector<Binding>& bindings, bool is_cost) {
      for (const Binding& b : bindings) {
        if (b.term->hessianIsZero()) continue;
        const Eigen::VectorXd w = is_cost ? Eigen::VectorXd::Ones(1)
                                          : Eigen::VectorXd(f.lambda.segment(b.row_start, b.term->rows()));
        const double t0 = dircon::threadCpuSeconds();
        termHessian(*b.term, p.gather(b, f.z), w, H, nested);
        ms[b.term->name()] += 1e3 * (dircon::threadCpuSeconds() - t0);
      }
    };
    blocks(p.costs(), true);
    blocks(p.constraints(), false);
  }
  for (const auto& [name, t] : ms) state.counters["ms_" + name] = t;
}

/// The planar walk of experiments/planar_biped_walk.yaml (quick tier, as
/// `dircon run` parses it; experiment::loadTrajectoryProblem).
const dircon::experiment::TrajectoryProblem& planarWalk() {
  static const auto walk = dircon::experiment::loadTrajectoryProblem(
      std::string(DIRCON_SOURCE_DIR) + "/experiments/planar_biped_walk.yaml", "quick");
  return walk;
}

/// The planar walk (planarWalk(), the §V seed 2) at its seeded initial
/// guess, multipliers N(0, 0.02²) from std::mt19937(42).
void BM_LagrangianHessianPlanarWalk(benchmark::State& state) {
  static const auto tr = [] {
    auto t = dircon::experiment::buildTranscription(planarWalk(), Method::kDircon);
    seedNominalGuess(*t, 2, planarWalk().input_amplitude, &std::cout);
    return t;
  }();
  const Problem& p = tr->problem();
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.02);
  Eigen::VectorXd lambda(p.numConstraints());
  for (int i = 0; i < lambda.size(); ++i) lambda(i) = noise(rng);
  hessianInJacobians(state, p, p.initialGuess(), lambda);
}

/// The planar walk solved from the §V seed 2 with the config's solver settings:
/// `exact` true with hessian_approximation exact, else its L-BFGS default;
/// counters: iterations, solved (Solve_Succeeded only), cost, cpu_s (thread CPU).
void BM_PlanarWalkSolve(benchmark::State& state, bool exact) {
  for (auto _ : state) {
    auto tr = dircon::experiment::buildTranscription(planarWalk(), Method::kDircon);
    seedNominalGuess(*tr, 2, planarWalk().input_amplitude, &std::cout);
    IpoptOptions o = planarWalk().ipopt;
    if (exact) o.hessian_approximation = "exact";
    o.max_cpu_time = 600.0;
    const double t0 = dircon::threadCpuSeconds();
    const SolveResult r = solveWithIpopt(tr->problem(), o);
    state.counters["cpu_s"] = dircon::threadCpuSeconds() - t0;
    state.counters["iterations"] = r.iterations;
    state.counters["solved"] = r.status == SolverStatus::kSolved ? 1 : 0;
    state.counters["cost"] = r.cost;
  }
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
BENCHMARK_CAPTURE(BM_LagrangianHessianStance, biped3d, std::string("biped3d"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HessianByTerm, biped3d, std::string("biped3d"), false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_HessianByTerm, biped3d_nested, std::string("biped3d"), true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_LagrangianHessianStance, planar_biped, std::string("planar_biped"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LagrangianHessianPlanarWalk)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanarWalkSolve, exact, true)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_PlanarWalkSolve, lbfgs, false)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_SwingUpMaximal, exact, 0)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SwingUpMaximal, lbfgs6, 6)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SwingUpMaximal, lbfgs20, 20)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
