#include "trajectory/model_hash.h"

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "common/json_file.h"
#include "common/sha256.h"

namespace dircon::trajectory {

ModelFileHash hashModelFiles(const std::string& model_file) {
  namespace fs = std::filesystem;
  const fs::path model_path(model_file);
  std::vector<std::pair<std::string, fs::path>> files = {{model_path.filename().string(), model_path}};
  try {
    const YAML::Node model = YAML::Load(readTextFile(model_path, "the model file"));
    if (model.IsMap() && model["urdf"] && model["urdf"].IsScalar()) {
      const std::string urdf = model["urdf"].Scalar();
      files.emplace_back(urdf, fs::path(urdf).is_absolute() ? fs::path(urdf) : model_path.parent_path() / urdf);
    }
  } catch (const std::exception&) {
    // The loader reports a malformed or oversized model file; hash what there is.
  }
  ModelFileHash out;
  std::string all;
  for (const auto& [name, path] : files) {
    const std::string text = readTextFile(path, "a robot file");
    out.files.emplace_back(name, sha256Hex(text));
    all += name + '\0' + text + '\0';
  }
  out.sha256 = sha256Hex(all);
  return out;
}

}  // namespace dircon::trajectory
