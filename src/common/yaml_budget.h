#pragma once
// A size budget for parsed YAML documents (model files, experiment
// configs). yaml-cpp keeps an alias (*a) as a second reference to the
// anchored node, so a short "billion laughs" document (each level a list of
// ten aliases of the level before) parses quickly but has 10^9 nodes once
// its aliases are followed: any walk over it (the duplicate-key check of
// the model files, a list reader) runs for hours. checkYamlBudget walks the
// document as its readers will, aliases followed, and stops at a node
// budget far above any real file, naming the file and the key path where
// the budget ran out. Needs yaml-cpp.
#include <cstddef>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/error.h"

namespace dircon {

/// Nodes one YAML input may have with its aliases followed: 100000, about
/// 100 times the largest model file or config of the suite.
inline constexpr std::size_t kMaxYamlNodes = 100000;

namespace detail {
inline void countYamlNodes(const YAML::Node& node, const std::string& where, std::size_t& left,
                           const std::string& file) {
  if (left == 0)
    throw InputError(file + ": " + (where.empty() ? "(top level)" : where) + ": the document has more than " +
                     std::to_string(kMaxYamlNodes) +
                     " nodes once its aliases are followed (an alias bomb?); refusing to read it");
  --left;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      countYamlNodes(kv.first, where, left, file);
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      countYamlNodes(kv.second, where.empty() ? key : where + "." + key, left, file);
    }
  } else if (node.IsSequence()) {
    std::size_t i = 0;
    for (const auto& element : node) countYamlNodes(element, where + "[" + std::to_string(i++) + "]", left, file);
  }
}
}  // namespace detail

/// InputError "<file>: <key path>: the document has more than N nodes once
/// its aliases are followed" for a document beyond kMaxYamlNodes.
inline void checkYamlBudget(const YAML::Node& root, const std::string& file) {
  std::size_t left = kMaxYamlNodes;
  detail::countYamlNodes(root, "", left, file);
}

}  // namespace dircon
