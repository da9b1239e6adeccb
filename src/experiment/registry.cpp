#include "experiment/registry.h"

#include <cctype>

#include "common/error.h"

namespace dircon::experiment {

Registry& Registry::global() {
  static Registry registry;
  return registry;
}

void Registry::add(Experiment e) {
  bool plain = !e.kind.empty();
  for (char c : e.kind) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!plain) throw ArgumentError("Registry::add: experiment kind '" + e.kind + "' is not a plain identifier");
  if (!e.run) throw ArgumentError("Registry::add: experiment '" + e.kind + "' has no function");
  for (size_t i = 0; i < e.tables.size(); ++i) {
    Table check(e.tables[i]);  // validates the columns
    for (size_t j = 0; j < i; ++j)
      if (e.tables[j].name == e.tables[i].name)
        throw ArgumentError("Registry::add: experiment '" + e.kind + "' declares table '" + e.tables[i].name + "' twice");
  }
  const std::string kind = e.kind;
  if (!experiments_.emplace(kind, std::move(e)).second)
    throw ArgumentError("Registry::add: experiment '" + kind + "' is registered twice");
}

const Experiment* Registry::find(const std::string& kind) const {
  const auto it = experiments_.find(kind);
  return it == experiments_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::kinds() const {
  std::vector<std::string> k;
  for (const auto& [name, e] : experiments_) k.push_back(name);
  return k;
}

bool registerExperiment(const std::string& kind, Schema schema, ExperimentFn fn, std::vector<TableSpec> tables,
                        CheckFn check) {
  Registry::global().add(Experiment{kind, std::move(schema), std::move(fn), std::move(tables), std::move(check)});
  return true;
}

const Experiment& findExperiment(const ExperimentFile& file, const Registry& registry) {
  const Experiment* e = registry.find(file.kind());
  if (e) return *e;
  std::string known;
  for (const auto& k : registry.kinds()) known += (known.empty() ? "" : ", ") + k;
  throw InputError(file.path() + ": experiment: unknown experiment kind '" + file.kind() +
                   "' (registered: " + (known.empty() ? "none" : known) + ")");
}

void validateTiers(const ExperimentFile& file, const Experiment& experiment) {
  for (const auto& t : file.tierNames()) file.tier(t).validate(experiment.schema, "experiment '" + file.kind() + "'");
  if (!experiment.check) return;
  for (const auto& t : file.tierNames()) {
    const Config tier = file.tier(t);  // its own record of the keys read
    experiment.check(tier);
    tier.checkAllUsed();
  }
}

}  // namespace dircon::experiment
