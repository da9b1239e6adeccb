#pragma once
// Shared fixtures for the experiment-framework tests: a scratch directory, a
// file writer, an exception matcher and a tiny test-only experiment "toy".
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "experiment/registry.h"

namespace dircon::experiment::testing {

namespace fs = std::filesystem;

/// A fresh directory under the system temp dir, removed at the end.
class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<int> n{0};
    path_ = fs::temp_directory_path() /
            ("dircon_experiment_test_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p;
  }

 private:
  fs::path path_;
};

/// Names in `dir` (including hidden ones), sorted; empty if it does not exist.
inline std::vector<std::string> listDir(const fs::path& dir) {
  std::vector<std::string> names;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Expects `f` to throw E whose message contains every one of `parts`.
template <class E = InputError>
void expectThrowWith(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "message: " << msg << "\nmissing: " << p;
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw the wrong exception type: " << e.what();
    return;
  }
  ADD_FAILURE() << "did not throw";
}

/// Schema of the toy experiment.
inline Schema toySchema() {
  return {
      ParamSpec("amplitude", ParamType::kDouble, "scale of the synthetic error").positive(),
      ParamSpec("N", ParamType::kInts, "knot counts").positive().nonEmpty(),
      ParamSpec("systems", ParamType::kRobots, "robots"),
      ParamSpec("method", ParamType::kString, "method").oneOf({"dircon", "hermite_simpson"}),
      ParamSpec("solver", ParamType::kMap, "solver settings")
          .optional()
          .withFields({ParamSpec("tol", ParamType::kDouble).positive(), ParamSpec("verbose", ParamType::kBool)}),
      ParamSpec("throw_midway", ParamType::kBool, "throw after recording results").optional(),
      ParamSpec("unused_option", ParamType::kString, "declared but never read").optional(),
      ParamSpec("tags", ParamType::kStrings, "may be empty").optional(),
  };
}

/// Synthetic experiment: error = amplitude * h^2 for h = 1/N, one CSV row
/// per N plus a failed row, metrics "<system>.<method>.error.N=<N>" and a
/// random draw "toy.random" (to test seeding).
inline void toyRun(const Config& cfg, RunContext& ctx) {
  const double a = cfg.getDouble("amplitude", Sign::kPositive);
  const auto Ns = cfg.getInts("N", Sign::kPositive);
  const auto systems = cfg.getRobots("systems");
  const std::string method = cfg.getString("method");
  if (cfg.has("solver")) {
    const Config s = cfg.child("solver");
    ctx.metric("toy.solver.tol", s.getDouble("tol", Sign::kPositive));
    ctx.log() << "verbose " << s.getBool("verbose") << "\n";
  }
  const bool throw_midway = cfg.has("throw_midway") && cfg.getBool("throw_midway");
  if (cfg.has("tags")) ctx.log() << cfg.getStrings("tags").size() << " tags\n";
  Table& t = ctx.table("sweep");
  for (const auto& robot : systems)
    for (int N : Ns) {
      const std::string sys = cfg.robotName(robot);  // a label, also for a robot given by its path
      const double h = 1.0 / N;
      t.addRow({sys, method, N, h, a * h * h, "ok"});
      ctx.metric(sys + "." + method + ".error.N=" + std::to_string(N), a * h * h);
    }
  t.addRow({cfg.robotName(systems[0]), method, 1000, 1e-3, std::nan(""), "solver failed"});
  ctx.fail(cfg.robotName(systems[0]) + "." + method + ".error.N=1000", "solver failed");
  ctx.metric("toy.random", std::uniform_real_distribution<double>(0, 1)(ctx.rng()));
  if (throw_midway) throw std::runtime_error("toy experiment: simulated crash midway");
}

/// The toy experiment's one table.
inline std::vector<TableSpec> toyTables() {
  return {{"sweep",
           {{"system", "", "robot"},
            {"method", "", "method"},
            {"N", "1", "number of segments"},
            {"h", "s", "knot spacing 1/N"},
            {"error", "m", "amplitude h^2"},
            {"status", "", "ok or the failure"}},
           "one synthetic sub-run"}};
}

inline Registry toyRegistry() {
  Registry r;
  r.add(Experiment{"toy", toySchema(), toyRun, toyTables()});
  return r;
}

/// A valid toy config; `extra_params` / `quick` are spliced in as YAML lines.
inline std::string toyConfig(const std::string& extra_params = "", const std::string& quick = "    N: [4, 8]\n") {
  return "experiment: toy\n"
         "description: synthetic experiment for tests\n"
         "seed: 42\n"
         "params:\n"
         "  amplitude: 2.0\n"
         "  N: [4, 8, 16]\n"
         "  systems: [pendulum]\n"
         "  method: dircon\n"
         "  solver: {tol: 1.0e-8, verbose: false}\n" +
         extra_params +
         "tiers:\n"
         "  quick:\n" +
         quick +
         "  full:\n"
         "    solver: {tol: 1.0e-10}\n";
}

}  // namespace dircon::experiment::testing
