#pragma once
// The experiment registry: experiment kind (the `experiment:` key of a
// config file) -> parameter schema + function. An experiment plugs in with
// one source file in src/experiment/ named *_experiment.cpp or
// convergence_*.cpp (the CMake glob compiles those straight into the
// `dircon` executable, so their static registration cannot be dropped by
// the linker):
//
//   #include "experiment/registry.h"
//   namespace dircon::experiment {
//   namespace {
//   const Schema kSchema = {
//       ParamSpec("systems", ParamType::kRobots, "robots to transcribe"),
//       ParamSpec("N", ParamType::kInts, "knot counts of the sweep").positive(),
//   };
//   void run(const Config& cfg, RunContext& ctx) {
//     for (const auto& robot : cfg.getRobots("systems")) ... ctx.metric(robot + ".order", p);
//   }
//   }  // namespace
//   DIRCON_REGISTER_EXPERIMENT(convergence_order, kSchema, run);
//   }  // namespace dircon::experiment
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "experiment/config.h"
#include "experiment/run_context.h"

namespace dircon::experiment {

using ExperimentFn = std::function<void(const Config& cfg, RunContext& ctx)>;

struct Experiment {
  std::string kind;
  Schema schema;  ///< allowed keys of params / every tier
  ExperimentFn run;
};

class Registry {
 public:
  /// The registry the `dircon` executable runs from.
  static Registry& global();
  /// ArgumentError if the kind is empty, not a plain identifier, or taken.
  void add(Experiment experiment);
  /// nullptr if unknown.
  const Experiment* find(const std::string& kind) const;
  std::vector<std::string> kinds() const;

 private:
  std::map<std::string, Experiment> experiments_;
};

/// Adds to Registry::global(); returns true (for static initialisers).
bool registerExperiment(const std::string& kind, Schema schema, ExperimentFn fn);

}  // namespace dircon::experiment

#define DIRCON_REGISTER_EXPERIMENT(kind, schema, fn) \
  static const bool dircon_experiment_registered_##kind = ::dircon::experiment::registerExperiment(#kind, schema, fn)
