// Timings of the multibody hot paths on every robot under DIRCON_ROBOTS_DIR
// (see bench/README.md for the measured table and the targets):
//   H       forwardKinematics(q) + massMatrix
//   C       forwardKinematics(q, v) + biasForces
//   fbar    forwardDynamics f̄(q, v, u, λ) (eq. 2), λ for all contacts (+ loops)
//   dfbar   forwardDynamicsDerivatives: f̄ and ∂f̄/∂(q, v, u, λ)
//   cfd     constrainedForwardDynamics for all contacts (+ loops)
//   dcfd    constrainedForwardDynamicsDerivatives: v̇, λ and ∂/∂(q, v, u)
// The state is one seeded random sample (seed printed) near the model's home
// pose, v tangent to the active constraints.
#include <benchmark/benchmark.h>

#include <iostream>

#include "../tests/multibody/robot_samples.h"
#include "multibody/derivatives.h"

using namespace dircon::multibody;
using namespace dircon::multibody::testing;

namespace {

constexpr unsigned kSeed = 20261213u;

struct Case {
  Model model;
  NamedSet all;  ///< all contacts (and loops)
  SampleState s;
};

void registerRobot(const std::shared_ptr<Case>& c, const std::string& robot) {
  const std::string tag = robot + "/" + c->all.label;
  benchmark::RegisterBenchmark((robot + "/H").c_str(), [c](benchmark::State& st) {
    Data<double> d(c->model);
    for (auto _ : st) {
      forwardKinematics(c->model, d, c->s.q);
      benchmark::DoNotOptimize(massMatrix(c->model, d).data());
    }
  });
  benchmark::RegisterBenchmark((robot + "/C").c_str(), [c](benchmark::State& st) {
    Data<double> d(c->model);
    for (auto _ : st) {
      forwardKinematics(c->model, d, c->s.q, c->s.v);
      benchmark::DoNotOptimize(biasForces(c->model, d, c->s.q, c->s.v).data());
    }
  });
  benchmark::RegisterBenchmark((tag + "/fbar").c_str(), [c](benchmark::State& st) {
    Data<double> d(c->model);
    for (auto _ : st)
      benchmark::DoNotOptimize(forwardDynamics(c->model, d, c->all.set, c->s.q, c->s.v, c->s.u, c->s.lambda).data());
  });
  benchmark::RegisterBenchmark((tag + "/dfbar").c_str(), [c](benchmark::State& st) {
    DerivativeWorkspace ws(c->model);
    ForwardDynamicsDerivatives out;
    for (auto _ : st) {
      forwardDynamicsDerivatives(c->model, ws, c->all.set, c->s.q, c->s.v, c->s.u, c->s.lambda, out);
      benchmark::DoNotOptimize(out.dvdot_dq.data());
    }
  });
  benchmark::RegisterBenchmark((tag + "/cfd").c_str(), [c](benchmark::State& st) {
    Data<double> d(c->model);
    for (auto _ : st)
      benchmark::DoNotOptimize(constrainedForwardDynamics(c->model, d, c->all.set, c->s.q, c->s.v, c->s.u).vdot.data());
  });
  benchmark::RegisterBenchmark((tag + "/dcfd").c_str(), [c](benchmark::State& st) {
    DerivativeWorkspace ws(c->model);
    ConstrainedDynamicsDerivatives out;
    for (auto _ : st) {
      constrainedForwardDynamicsDerivatives(c->model, ws, c->all.set, c->s.q, c->s.v, c->s.u, out);
      benchmark::DoNotOptimize(out.dvdot_dq.data());
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  std::cout << "bench_multibody: state seed " << kSeed << ", robots in " << DIRCON_ROBOTS_DIR << "\n";
  for (const auto& file : robotModelFiles()) {
    auto c = std::make_shared<Case>();
    c->model = loadModel(file);
    c->all = contactSets(c->model).back();
    std::mt19937 rng(kSeed);
    c->s = sampleState(c->model, c->all.set, rng);
    registerRobot(c, robotName(file));
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
