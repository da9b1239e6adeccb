// libFuzzer harness for the model-file + URDF loader (multibody::loadModel).
//
// Input: the text of a model file (YAML, robots/README.md), a separator line
// "#@URDF@" and the text of a URDF. Both are written into a per-process
// scratch directory as model.yaml and robot.urdf (the seeds' `urdf:` key
// names robot.urdf), and loadModel() reads them through the real file path.
// dircon::InputError and dircon::ArgumentError are the expected outcomes of
// bad input; any other exception, a crash, a hang or a sanitizer report is a
// finding. Built only with -DDIRCON_BUILD_FUZZERS=ON and clang (scripts/fuzz.sh).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"
#include "multibody/model.h"

namespace {
namespace fs = std::filesystem;

const std::string kSeparator = "\n#@URDF@\n";

const fs::path& scratchDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("dircon_fuzz_model_loader." + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) {
    std::fprintf(stderr, "fuzz_model_loader: cannot write %s\n", path.c_str());
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t cut = input.find(kSeparator);
  const std::string yaml = cut == std::string::npos ? input : input.substr(0, cut);
  const std::string urdf = cut == std::string::npos ? std::string() : input.substr(cut + kSeparator.size());
  const fs::path model_file = scratchDir() / "model.yaml";
  writeFile(model_file, yaml);
  writeFile(scratchDir() / "robot.urdf", urdf);
  try {
    const dircon::multibody::Model model = dircon::multibody::loadModel(model_file.string());
    (void)model.totalMass();
  } catch (const dircon::InputError&) {
  } catch (const dircon::ArgumentError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_model_loader: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
