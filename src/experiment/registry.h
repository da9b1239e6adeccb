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
//   void check(const Config& cfg) { ... read every key, load the robots, check names ... }
//   DIRCON_REGISTER_EXPERIMENT(convergence_order, kSchema, run, kTables, check);
//   }  // namespace dircon::experiment
//
// `check` reads and checks one tier as `run` will before it computes
// anything (robots, contact and coordinate names, bounds across keys: the
// checks the schema cannot express), without solving anything. Before any
// tier runs, `dircon run` and `dircon list` validate every tier of the
// config with it (validateTiers), so a quick run also refuses a mistake in
// tiers.full.
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "experiment/config.h"
#include "experiment/run_context.h"

namespace dircon::experiment {

using ExperimentFn = std::function<void(const Config& cfg, RunContext& ctx)>;
/// Reads and checks every key of one tier as the run will, computing
/// nothing: InputError naming the file and the key.
using CheckFn = std::function<void(const Config& cfg)>;

struct Experiment {
  Experiment(std::string kind_, Schema schema_, ExperimentFn run_, std::vector<TableSpec> tables_ = {},
             CheckFn check_ = {})
      : kind(std::move(kind_)), schema(std::move(schema_)), run(std::move(run_)), tables(std::move(tables_)),
        check(std::move(check_)) {}
  std::string kind;
  Schema schema;  ///< allowed keys of params / every tier
  ExperimentFn run;
  std::vector<TableSpec> tables;  ///< the tables it may write (RunContext::table)
  CheckFn check;  ///< the checks beyond the schema (empty: the schema alone)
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
bool registerExperiment(const std::string& kind, Schema schema, ExperimentFn fn, std::vector<TableSpec> tables = {},
                        CheckFn check = {});

/// The registered experiment of `file` (InputError naming the file's
/// `experiment:` key and the registered kinds if there is none).
const Experiment& findExperiment(const ExperimentFile& file, const Registry& registry);

/// What `dircon run` and `dircon list` do before any tier runs: every tier of
/// `file` against the experiment's schema, then its check, then that every
/// key of the tier was read (a key no run reads would have no effect).
/// InputError naming the file and the first bad key, e.g.
/// "x.yaml: tiers.full.modes[1].contacts[0]: robot 'r' has no contact 'hand'".
void validateTiers(const ExperimentFile& file, const Experiment& experiment);

}  // namespace dircon::experiment

/// DIRCON_REGISTER_EXPERIMENT(kind, schema, fn[, tables[, check]])
#define DIRCON_REGISTER_EXPERIMENT(kind, schema, ...) \
  static const bool dircon_experiment_registered_##kind =  \
      ::dircon::experiment::registerExperiment(#kind, schema, __VA_ARGS__)
