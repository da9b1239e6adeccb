// Timings of the multibody hot paths on every robot under DIRCON_ROBOTS_DIR
// (see bench/README.md for the measured table and the targets):
//   H       forwardKinematics(q) + massMatrix
//   C       forwardKinematics(q, v) + biasForces
//   fbar    forwardDynamics f̄(q, v, u, λ) (eq. 2), λ for all contacts (+ loops)
//   dfbar   forwardDynamicsDerivatives: f̄ and ∂f̄/∂(q, v, u, λ)
//   cfd     constrainedForwardDynamics for all contacts (+ loops)
//   dcfd    constrainedForwardDynamicsDerivatives: v̇, λ and ∂/∂(q, v, u)
//   dfbar_analytic, dcfd_analytic   the same from the analytic derivatives
//           (analytic_derivatives.h); counter analytic/AD = CPU-time ratio to
//           the autodiff version, measured interleaved in the same run
//   simbody/H, simbody/C, simbody/cfd, simbody/fd_dcfd   the peer: Simbody
//           through the project's bridge (src/reference/simbody_model.h) on
//           pendulum, planar_biped and biped3d; fd_dcfd is a one-sided finite
//           difference of its constrained forward dynamics over (q, v)
//           (2 nv + 1 evaluations); counter ours/Simbody = CPU-time ratio of
//           H, C, cfd and dcfd_analytic to it, measured interleaved
// The state is one seeded random sample (seed printed) near the model's home
// pose, v tangent to the active constraints.
#include <benchmark/benchmark.h>

#include <time.h>

#include <iostream>
#include <set>

#include "../tests/multibody/robot_samples.h"
#include "multibody/analytic_derivatives.h"
#include "multibody/derivatives.h"
#include "reference/simbody_model.h"

using namespace dircon::multibody;
using namespace dircon::multibody::testing;

namespace {

constexpr unsigned kSeed = 20261213u;
/// Robots that get the Simbody peer.
const std::set<std::string> kSimbodyPeers = {"pendulum", "planar_biped", "biped3d"};

struct Case {
  Model model;
  NamedSet all;  ///< all contacts (and loops)
  SampleState s;
};

double cpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU-time ratio t(a) / t(b) per call, from 10 alternating blocks of calls
/// of about 5 ms each, so that both see the same machine load.
template <class A, class B>
double interleavedRatio(const A& a, const B& b) {
  int reps = 1;
  for (double t0 = cpuSeconds(); cpuSeconds() - t0 < 5e-3; reps *= 2)
    for (int k = 0; k < reps; ++k) a();
  double ta = 0.0, tb = 0.0;
  for (int round = 0; round < 10; ++round) {
    double t0 = cpuSeconds();
    for (int k = 0; k < reps; ++k) a();
    ta += cpuSeconds() - t0;
    t0 = cpuSeconds();
    for (int k = 0; k < reps; ++k) b();
    tb += cpuSeconds() - t0;
  }
  return ta / tb;
}

/// Simbody's constrained forward dynamics [v̇; λ] at (q, v) with input u.
Eigen::VectorXd simbodyDynamics(dircon::reference::SimbodyModel& sim, const ConstraintSet& set,
                                const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u) {
  sim.setState(q, v);
  const auto r = sim.constrainedDynamics(set, u);
  Eigen::VectorXd y(r.vdot.size() + r.lambda.size());
  y << r.vdot, r.lambda;
  return y;
}

/// One-sided finite difference of simbodyDynamics over (q, v), step 1e-7.
Eigen::MatrixXd simbodyDynamicsDerivative(dircon::reference::SimbodyModel& sim, const Case& c) {
  const int n = c.model.nv();
  const Eigen::VectorXd y0 = simbodyDynamics(sim, c.all.set, c.s.q, c.s.v, c.s.u);
  Eigen::MatrixXd D(y0.size(), 2 * n);
  constexpr double h = 1e-7;
  for (int j = 0; j < 2 * n; ++j) {
    Eigen::VectorXd q = c.s.q, v = c.s.v;
    (j < n ? q(j) : v(j - n)) += h;
    D.col(j) = (simbodyDynamics(sim, c.all.set, q, v, c.s.u) - y0) / h;
  }
  return D;
}

/// The Simbody peer of H, C, constrained forward dynamics and its derivative.
void registerSimbody(const std::shared_ptr<Case>& c, const std::string& robot) {
  using dircon::reference::SimbodyModel;
  const std::string tag = robot + "/" + c->all.label;
  benchmark::RegisterBenchmark((robot + "/simbody/H").c_str(), [c](benchmark::State& st) {
    SimbodyModel sim(c->model);
    auto simH = [&] {
      sim.setState(c->s.q, c->s.v);
      benchmark::DoNotOptimize(sim.massMatrix().data());
    };
    for (auto _ : st) simH();
    Data<double> d(c->model);
    st.counters["ours/Simbody"] = interleavedRatio([&] {
      forwardKinematics(c->model, d, c->s.q);
      benchmark::DoNotOptimize(massMatrix(c->model, d).data());
    }, simH);
  });
  benchmark::RegisterBenchmark((robot + "/simbody/C").c_str(), [c](benchmark::State& st) {
    SimbodyModel sim(c->model);
    auto simC = [&] {
      sim.setState(c->s.q, c->s.v);
      benchmark::DoNotOptimize(sim.biasForces().data());
    };
    for (auto _ : st) simC();
    Data<double> d(c->model);
    st.counters["ours/Simbody"] = interleavedRatio([&] {
      forwardKinematics(c->model, d, c->s.q, c->s.v);
      benchmark::DoNotOptimize(biasForces(c->model, d, c->s.q, c->s.v).data());
    }, simC);
  });
  benchmark::RegisterBenchmark((tag + "/simbody/cfd").c_str(), [c](benchmark::State& st) {
    SimbodyModel sim(c->model);
    auto simF = [&] { benchmark::DoNotOptimize(simbodyDynamics(sim, c->all.set, c->s.q, c->s.v, c->s.u).data()); };
    for (auto _ : st) simF();
    Data<double> d(c->model);
    st.counters["ours/Simbody"] = interleavedRatio([&] {
      benchmark::DoNotOptimize(constrainedForwardDynamics(c->model, d, c->all.set, c->s.q, c->s.v, c->s.u).vdot.data());
    }, simF);
  });
  benchmark::RegisterBenchmark((tag + "/simbody/fd_dcfd").c_str(), [c](benchmark::State& st) {
    SimbodyModel sim(c->model);
    auto simD = [&] { benchmark::DoNotOptimize(simbodyDynamicsDerivative(sim, *c).data()); };
    for (auto _ : st) simD();
    DerivativeWorkspace ws(c->model);
    ConstrainedDynamicsDerivatives out;
    st.counters["ours/Simbody"] = interleavedRatio([&] {
      constrainedForwardDynamicsDerivativesAnalytic(c->model, ws, c->all.set, c->s.q, c->s.v, c->s.u, out);
      benchmark::DoNotOptimize(out.dvdot_dq.data());
    }, simD);
  });
}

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
  benchmark::RegisterBenchmark((tag + "/dfbar_analytic").c_str(), [c](benchmark::State& st) {
    DerivativeWorkspace ws(c->model);
    ForwardDynamicsDerivatives out;
    auto analytic = [&] {
      forwardDynamicsDerivativesAnalytic(c->model, ws, c->all.set, c->s.q, c->s.v, c->s.u, c->s.lambda, out);
      benchmark::DoNotOptimize(out.dvdot_dq.data());
    };
    for (auto _ : st) analytic();
    st.counters["analytic/AD"] = interleavedRatio(analytic, [&] {
      forwardDynamicsDerivatives(c->model, ws, c->all.set, c->s.q, c->s.v, c->s.u, c->s.lambda, out);
      benchmark::DoNotOptimize(out.dvdot_dq.data());
    });
  });
  benchmark::RegisterBenchmark((tag + "/dcfd_analytic").c_str(), [c](benchmark::State& st) {
    DerivativeWorkspace ws(c->model);
    ConstrainedDynamicsDerivatives out;
    auto analytic = [&] {
      constrainedForwardDynamicsDerivativesAnalytic(c->model, ws, c->all.set, c->s.q, c->s.v, c->s.u, out);
      benchmark::DoNotOptimize(out.dvdot_dq.data());
    };
    for (auto _ : st) analytic();
    st.counters["analytic/AD"] = interleavedRatio(analytic, [&] {
      constrainedForwardDynamicsDerivatives(c->model, ws, c->all.set, c->s.q, c->s.v, c->s.u, out);
      benchmark::DoNotOptimize(out.dvdot_dq.data());
    });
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
    if (kSimbodyPeers.count(robotName(file))) registerSimbody(c, robotName(file));
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
