#pragma once
// Reading text and JSON files with errors that name the file: shared by the
// experiment runner (metrics, baselines, provenance, failures) and the
// trajectory files (trajectory/trajectory_file.h). Needs nlohmann_json.
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/text_file.h"

namespace dircon {

/// Parses `text` (the content of file `path`): InputError "<path>: malformed
/// JSON: ..." on a parse error (a truncated file among them), and "<path>:
/// <key path>: duplicate key" for an object key given twice (nlohmann would
/// silently keep the last), and "<path>: <key path>: a number out of the
/// range of a double" for a literal such as 1e999.
inline nlohmann::json parseJsonStrict(const std::string& text, const std::filesystem::path& path) {
  using nlohmann::json;
  // The keys seen in each open object (innermost last) and the key path.
  std::vector<std::set<std::string>> seen;
  std::vector<std::string> keys;
  const auto where = [&](const std::string& last) {
    std::string p;  // the enclosing objects' keys (the innermost entry is the current object's)
    for (size_t i = 0; i + 1 < keys.size(); ++i) p += keys[i] + ".";
    return p + last;
  };
  const json::parser_callback_t check = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: seen.emplace_back(); keys.emplace_back(); break;
      case json::parse_event_t::object_end: seen.pop_back(); keys.pop_back(); break;
      case json::parse_event_t::key: {
        const std::string k = parsed.get<std::string>();
        if (!seen.back().insert(k).second) throw InputError(path.string() + ": " + where(k) + ": duplicate key");
        keys.back() = k;
        break;
      }
      default: break;
    }
    return true;
  };
  try {
    return json::parse(text, check);
  } catch (const json::parse_error& e) {
    throw InputError(path.string() + ": malformed JSON: " + e.what());
  } catch (const json::exception& e) {  // out_of_range.406: a number such as 1e999 beyond a double
    std::string at;
    for (const auto& k : keys) at += (at.empty() || k.empty() ? "" : ".") + k;
    throw InputError(path.string() + ": " + (at.empty() ? std::string("(top level)") : at) +
                     ": a number out of the range of a double (" + e.what() + ")");
  }
}

/// readTextFile + parseJsonStrict.
inline nlohmann::json readJsonFile(const std::filesystem::path& path, const std::string& what) {
  return parseJsonStrict(readTextFile(path, what), path);
}

}  // namespace dircon
