// libFuzzer harness for the experiment-config reader: ExperimentFile::parse
// of the input as the text of experiments/<name>.yaml, then every tier
// validated against the schema of the registered experiment kind it names
// (convergence_order is linked in), as `dircon run` and `dircon list` do
// before any work. No experiment is run. dircon::InputError is the expected
// outcome of bad input; any other exception, a crash, a hang or a sanitizer
// report is a finding. Robot names resolve against the suite's robots/.
// Built only with -DDIRCON_BUILD_FUZZERS=ON and clang (scripts/fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "common/error.h"
#include "experiment/config.h"
#include "experiment/registry.h"

namespace ex = dircon::experiment;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ex::ExperimentFile file =
        ex::ExperimentFile::parse(text, DIRCON_SOURCE_DIR "/experiments/fuzz_input.yaml", ex::RobotSearchPath(DIRCON_ROBOTS_DIR));
    const ex::Experiment* kind = ex::Registry::global().find(file.kind());
    if (!kind) return 0;  // unknown kind: the CLI's InputError, nothing more to check
    for (const auto& t : file.tierNames()) file.tier(t).validate(kind->schema, "experiment '" + file.kind() + "'");
  } catch (const dircon::InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_experiment_config: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
