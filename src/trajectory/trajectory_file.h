#pragma once
// Trajectory files: a plan (trajectory.h) as one JSON document that the
// library loads back, for the stabilisation work, the figures and other
// experiments. The format is documented in src/trajectory/README.md:
//
//   {"format": "dircon_trajectory", "version": 1,
//    "robot": {"name", "model_sha256", "nq", "nu"},
//    "modes": [{"name", "contacts": [...], "start_time", "end_time",
//               "knot_times": [...],
//               "state":  {"times": [...], "values": [[2 nq] per time], "slopes": [[2 nq] per time]},
//               "input":  {"times": [...], "values": [[nu] per time]},
//               "force":  {"times": [...], "values": [[d] per time]},
//               "impulse": [d] or []}, ...],
//    "terrain": {"kind": "flat" | "step", "z0", "step_x", "step_height"}}   (optional)
//
// The terrain is the one the plan was made on (multibody/terrain.h). Files
// written before it was stored lack the key; they load as before, and
// trajectoryTerrain() says so (std::nullopt) so a reader can fall back on the
// config that made the plan (experiment/plan_source.h).
//
// Numbers are written by nlohmann-json as the shortest text that parses back
// to the same double, so a save/load round trip is exact.
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "multibody/terrain.h"
#include "trajectory/trajectory.h"

namespace dircon::trajectory {

inline constexpr const char* kTrajectoryFormat = "dircon_trajectory";
inline constexpr int kTrajectoryFormatVersion = 1;

/// The document of `plan` for the robot whose model hash is `model_sha256`
/// (hashModelFiles(...).sha256, model_hash.h), with the `terrain` key if
/// `terrain` is given.
nlohmann::json trajectoryToJson(const Trajectory& plan, const std::string& model_sha256,
                                const std::optional<multibody::Terrain>& terrain = std::nullopt);

/// A terrain as the file's `terrain` value, and back. terrainFromJson throws
/// InputError naming `file` and `key` for a value that is not an object with
/// `kind` flat or step and finite numbers z0 (and, for a step, step_x and
/// step_height; all default 0), or has another key.
nlohmann::json terrainToJson(const multibody::Terrain& terrain);
multibody::Terrain terrainFromJson(const nlohmann::json& v, const std::filesystem::path& file, const std::string& key);

/// The terrain stored in a trajectory document; std::nullopt for a file
/// written before the terrain was stored. InputError as terrainFromJson.
std::optional<multibody::Terrain> trajectoryTerrain(const nlohmann::json& doc, const std::filesystem::path& file);

/// Writes `plan` to `file` with the identity of the robot of `model_file`
/// (its name and hashModelFiles(model_file).sha256) and the terrain it was
/// made on (`terrain`; no key if not given). Throws ArgumentError
/// if the plan is not one of that model (Trajectory::checkModel), InputError
/// if the model file cannot be read, std::runtime_error naming the file if
/// it cannot be written.
void saveTrajectory(const std::filesystem::path& file, const Trajectory& plan, const std::string& model_file,
                    const std::optional<multibody::Terrain>& terrain = std::nullopt);

/// Reads a trajectory file for the robot of `model_file`. InputError naming
/// the file and the key (e.g. "plan.json: modes[1].state.values[3]: has 7
/// numbers, expected 2 nq = 8") for: an unreadable, truncated or malformed
/// file, a duplicate key, another format or version, a missing key or a value
/// of the wrong kind, wrong sizes, a robot name or model hash other than
/// the model file's (a trajectory for another robot, or for an edited model),
/// and anything the Trajectory constructor or checkModel refuses (times not
/// increasing, modes not consecutive, a contact the model lacks, ...), and a
/// malformed `terrain` (read it with trajectoryTerrain).
Trajectory loadTrajectory(const std::filesystem::path& file, const std::string& model_file);

/// As loadTrajectory, from a parsed document (`file` only names it in errors).
Trajectory trajectoryFromJson(const nlohmann::json& doc, const std::filesystem::path& file,
                              const std::string& model_file);

}  // namespace dircon::trajectory
