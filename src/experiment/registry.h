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
//   const std::vector<TableSpec> kTables = {{"sweep", {
//       {"system", "", "robot"}, {"N", "1", "number of segments"}, {"h", "s", "knot spacing T/N"}}}};
//   DIRCON_REGISTER_EXPERIMENT(convergence_order, kSchema, run, kTables);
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
  std::vector<TableSpec> tables;  ///< the tables it may write (RunContext::table)
};

class Registry {
 public:
  /// The registry the `dircon` executable runs from.
  static Registry& global();
  /// ArgumentError if the kind is empty, not a plain identifier, or taken,
  /// or a table is declared twice.
  void add(Experiment experiment);
  /// nullptr if unknown.
  const Experiment* find(const std::string& kind) const;
  std::vector<std::string> kinds() const;

 private:
  std::map<std::string, Experiment> experiments_;
};

/// Adds to Registry::global(); returns true (for static initialisers).
bool registerExperiment(const std::string& kind, Schema schema, ExperimentFn fn, std::vector<TableSpec> tables = {});

}  // namespace dircon::experiment

/// DIRCON_REGISTER_EXPERIMENT(kind, schema, fn[, tables])
#define DIRCON_REGISTER_EXPERIMENT(kind, schema, ...) \
  static const bool dircon_experiment_registered_##kind =  \
      ::dircon::experiment::registerExperiment(#kind, schema, __VA_ARGS__)
