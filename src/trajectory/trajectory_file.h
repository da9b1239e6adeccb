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
//               "impulse": [d] or []}, ...]}
//
// Numbers are written by nlohmann-json as the shortest text that parses back
// to the same double, so a save/load round trip is exact.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "trajectory/trajectory.h"

namespace dircon::trajectory {

inline constexpr const char* kTrajectoryFormat = "dircon_trajectory";
inline constexpr int kTrajectoryFormatVersion = 1;

/// The document of `plan` for the robot whose model hash is `model_sha256`
/// (hashModelFiles(...).sha256, model_hash.h).
nlohmann::json trajectoryToJson(const Trajectory& plan, const std::string& model_sha256);

/// Writes `plan` to `file` with the identity of the robot of `model_file`
/// (its name and hashModelFiles(model_file).sha256). Throws ArgumentError
/// if the plan is not one of that model (Trajectory::checkModel), InputError
/// if the model file cannot be read, std::runtime_error naming the file if
/// it cannot be written.
void saveTrajectory(const std::filesystem::path& file, const Trajectory& plan, const std::string& model_file);

/// Reads a trajectory file for the robot of `model_file`. InputError naming
/// the file and the key (e.g. "plan.json: modes[1].state.values[3]: has 7
/// numbers, expected 2 nq = 8") for: an unreadable, truncated or malformed
/// file, a duplicate key, another format or version, a missing key or a value
/// of the wrong kind, wrong sizes, a robot name or model hash other than
/// the model file's (a trajectory for another robot, or for an edited model),
/// and anything the Trajectory constructor or checkModel refuses (times not
/// increasing, modes not consecutive, a contact the model lacks, ...).
Trajectory loadTrajectory(const std::filesystem::path& file, const std::string& model_file);

/// As loadTrajectory, from a parsed document (`file` only names it in errors).
Trajectory trajectoryFromJson(const nlohmann::json& doc, const std::filesystem::path& file,
                              const std::string& model_file);

}  // namespace dircon::trajectory
