#pragma once
// The fixed identity of a robot's model: SHA-256 over its model file and the
// URDF that file names, as provenance.json's `model_sha256` (the same value),
// so a trajectory file can refuse a robot other than the one it was planned for.
#include <string>
#include <utility>
#include <vector>

namespace dircon::trajectory {

struct ModelFileHash {
  /// SHA-256 (hex) of name₀ NUL text₀ NUL name₁ NUL text₁ NUL over the
  /// model file (name: its file name, e.g. "model.yaml") and the URDF (name:
  /// the model file's `urdf:` value).
  std::string sha256;
  /// (name, SHA-256 of its text) per file, model file first.
  std::vector<std::pair<std::string, std::string>> files;
};

/// Hashes `model_file` and the URDF its `urdf:` key names (relative to the
/// model file's directory). A model file that is not YAML, or has no scalar
/// `urdf:`, is hashed alone (the loader reports such a file). InputError
/// naming the file if one cannot be read.
ModelFileHash hashModelFiles(const std::string& model_file);

}  // namespace dircon::trajectory
