#include "trajectory/trajectory_file.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/json_file.h"
#include "multibody/constraints.h"
#include "multibody/model.h"
#include "trajectory/model_hash.h"

namespace dircon::trajectory {
namespace {

using nlohmann::json;

json vectorJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

/// One entry per column (one sample per time).
json columnsJson(const Eigen::MatrixXd& M) {
  json a = json::array();
  for (Eigen::Index k = 0; k < M.cols(); ++k) a.push_back(vectorJson(M.col(k)));
  return a;
}

/// Typed access to the document; every error names the file and the key path.
class Reader {
 public:
  explicit Reader(const std::filesystem::path& file) : file_(file.string()) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(file_ + ": " + (key.empty() ? std::string() : key + ": ") + what);
  }

  /// `v` must be an object with exactly the keys `required` (and any of `optional`).
  void keys(const json& v, const std::string& key, std::set<std::string> required,
            std::set<std::string> optional = {}) const {
    if (!v.is_object()) fail(key, "expected an object");
    for (const auto& [k, unused] : v.items()) {
      (void)unused;
      if (!required.count(k) && !optional.count(k)) fail(join(key, k), "unknown key");
    }
    for (const auto& k : required)
      if (!v.contains(k)) fail(join(key, k), "missing");
  }
  static std::string join(const std::string& key, const std::string& k) { return key.empty() ? k : key + "." + k; }
  static std::string at(const std::string& key, size_t i) { return key + "[" + std::to_string(i) + "]"; }

  std::string string(const json& v, const std::string& key) const {
    if (!v.is_string()) fail(key, "expected a string");
    return v.get<std::string>();
  }
  int integer(const json& v, const std::string& key) const {
    if (!v.is_number_integer()) fail(key, "expected an integer");
    return v.get<int>();
  }
  const json& array(const json& v, const std::string& key) const {
    if (!v.is_array()) fail(key, "expected an array");
    return v;
  }
  /// An array of `size` numbers (size < 0: any).
  Eigen::VectorXd vector(const json& v, const std::string& key, int size, const std::string& size_name) const {
    array(v, key);
    if (size >= 0 && static_cast<int>(v.size()) != size)
      fail(key, "has " + std::to_string(v.size()) + " numbers, expected " + size_name);
    Eigen::VectorXd out(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) fail(at(key, i), "expected a number");
      out(static_cast<Eigen::Index>(i)) = v[i].get<double>();
    }
    return out;
  }
  /// An array of `cols` arrays of `rows` numbers each: rows x cols.
  Eigen::MatrixXd columns(const json& v, const std::string& key, int rows, const std::string& rows_name,
                          Eigen::Index cols) const {
    array(v, key);
    if (static_cast<Eigen::Index>(v.size()) != cols)
      fail(key, "has " + std::to_string(v.size()) + " entries, expected one per time (" + std::to_string(cols) + ")");
    Eigen::MatrixXd M(rows, cols);
    for (size_t k = 0; k < v.size(); ++k) M.col(static_cast<Eigen::Index>(k)) = vector(v[k], at(key, k), rows, rows_name);
    return M;
  }

 private:
  std::string file_;
};

/// {"times", "values"[, "slopes"]} of a signal with `rows` entries per sample.
struct Samples {
  Eigen::VectorXd times;
  Eigen::MatrixXd values, slopes;
};
Samples readSamples(const Reader& r, const json& v, const std::string& key, int rows, const std::string& rows_name,
                    bool with_slopes) {
  if (with_slopes)
    r.keys(v, key, {"times", "values", "slopes"});
  else
    r.keys(v, key, {"times", "values"});
  Samples s;
  s.times = r.vector(v["times"], key + ".times", -1, "");
  s.values = r.columns(v["values"], key + ".values", rows, rows_name, s.times.size());
  if (with_slopes) s.slopes = r.columns(v["slopes"], key + ".slopes", rows, rows_name, s.times.size());
  return s;
}

}  // namespace

json terrainToJson(const multibody::Terrain& terrain) {
  if (terrain.kind == multibody::Terrain::Kind::kFlat) return {{"kind", "flat"}, {"z0", terrain.z0}};
  return {{"kind", "step"}, {"z0", terrain.z0}, {"step_x", terrain.step_x}, {"step_height", terrain.step_height}};
}

multibody::Terrain terrainFromJson(const json& v, const std::filesystem::path& file, const std::string& key) {
  const Reader r(file);
  r.keys(v, key, {"kind"}, {"z0", "step_x", "step_height"});
  const std::string kind = r.string(v["kind"], key + ".kind");
  if (kind != "flat" && kind != "step") r.fail(key + ".kind", "'" + kind + "' is not flat or step");
  if (kind == "flat" && (v.contains("step_x") || v.contains("step_height")))
    r.fail(key, "a flat terrain has no step_x or step_height");
  const auto number = [&](const char* k) {
    if (!v.contains(k)) return 0.0;
    if (!v[k].is_number() || !std::isfinite(v[k].get<double>())) r.fail(key + "." + k, "expected a finite number");
    return v[k].get<double>();
  };
  if (kind == "flat") return multibody::Terrain::flat(number("z0"));
  return multibody::Terrain::step(number("step_x"), number("step_height"), number("z0"));
}

std::optional<multibody::Terrain> trajectoryTerrain(const json& doc, const std::filesystem::path& file) {
  if (!doc.is_object() || !doc.contains("terrain")) return std::nullopt;
  return terrainFromJson(doc["terrain"], file, "terrain");
}

json trajectoryToJson(const Trajectory& plan, const std::string& model_sha256,
                      const std::optional<multibody::Terrain>& terrain) {
  json modes = json::array();
  for (const Mode& M : plan.modes()) {
    modes.push_back({{"name", M.name},
                     {"contacts", M.contacts},
                     {"start_time", M.startTime()},
                     {"end_time", M.endTime()},
                     {"knot_times", vectorJson(M.knot_times)},
                     {"state",
                      {{"times", vectorJson(M.state.times())},
                       {"values", columnsJson(M.state.values())},
                       {"slopes", columnsJson(M.state.slopes())}}},
                     {"input", {{"times", vectorJson(M.input.times())}, {"values", columnsJson(M.input.values())}}},
                     {"force", {{"times", vectorJson(M.force.times())}, {"values", columnsJson(M.force.values())}}},
                     {"impulse", vectorJson(M.impulse)}});
  }
  json doc = {{"format", kTrajectoryFormat},
              {"version", kTrajectoryFormatVersion},
              {"robot", {{"name", plan.robot()}, {"model_sha256", model_sha256}, {"nq", plan.nq()}, {"nu", plan.nu()}}},
              {"modes", modes}};
  if (terrain) doc["terrain"] = terrainToJson(*terrain);
  return doc;
}

void saveTrajectory(const std::filesystem::path& file, const Trajectory& plan, const std::string& model_file,
                    const std::optional<multibody::Terrain>& terrain) {
  plan.checkModel("saveTrajectory", multibody::loadModel(model_file));
  // Compact (one line): a plan holds thousands of numbers.
  const std::string text = trajectoryToJson(plan, hashModelFiles(model_file).sha256, terrain).dump() + "\n";
  writeTextFileAtomic(file, text, "the trajectory file");  // nothing half-written on a full disk
}

Trajectory loadTrajectory(const std::filesystem::path& file, const std::string& model_file) {
  return trajectoryFromJson(readJsonFile(file, "the trajectory file"), file, model_file);
}

Trajectory trajectoryFromJson(const json& doc, const std::filesystem::path& file, const std::string& model_file) {
  const Reader r(file);
  r.keys(doc, "", {"format", "version", "robot", "modes"}, {"terrain"});
  trajectoryTerrain(doc, file);  // a malformed terrain is refused here too
  if (r.string(doc["format"], "format") != kTrajectoryFormat)
    r.fail("format", "'" + doc["format"].get<std::string>() + "' is not '" + kTrajectoryFormat + "'");
  if (const int v = r.integer(doc["version"], "version"); v != kTrajectoryFormatVersion)
    r.fail("version", std::to_string(v) + " is not supported (this library reads version " +
                          std::to_string(kTrajectoryFormatVersion) + ")");

  // The robot: name, then the model hash, then the sizes.
  const json& robot = doc["robot"];
  r.keys(robot, "robot", {"name", "model_sha256", "nq", "nu"});
  const multibody::Model model = multibody::loadModel(model_file);
  const std::string name = r.string(robot["name"], "robot.name");
  if (name != model.name)
    r.fail("robot.name", "the trajectory is for robot '" + name + "', but " + model_file + " is robot '" +
                             model.name + "'");
  const std::string sha = r.string(robot["model_sha256"], "robot.model_sha256");
  const std::string expected_sha = hashModelFiles(model_file).sha256;
  if (sha != expected_sha)
    r.fail("robot.model_sha256", sha + " differs from " + expected_sha + ", the hash of " + model_file +
                                     " and its URDF: the trajectory was planned for another version of robot '" +
                                     name + "'");
  const int nq = r.integer(robot["nq"], "robot.nq"), nu = r.integer(robot["nu"], "robot.nu");
  if (nq != model.nq() || nu != model.nu())
    r.fail("robot", "nq = " + std::to_string(nq) + ", nu = " + std::to_string(nu) + ", but robot '" + name +
                        "' has nq = " + std::to_string(model.nq()) + ", nu = " + std::to_string(model.nu()));

  const json& modes_json = r.array(doc["modes"], "modes");
  if (modes_json.empty()) r.fail("modes", "is empty");
  std::vector<Mode> modes;
  for (size_t j = 0; j < modes_json.size(); ++j) {
    const std::string key = Reader::at("modes", j);
    const json& m = modes_json[j];
    r.keys(m, key, {"name", "contacts", "start_time", "end_time", "knot_times", "state", "input", "force", "impulse"});
    Mode M{r.string(m["name"], key + ".name"), {}, CubicHermiteSpline(Eigen::VectorXd::LinSpaced(2, 0, 1),
                                                                      Eigen::MatrixXd(0, 2), Eigen::MatrixXd(0, 2)),
           FirstOrderHold::constant(Eigen::VectorXd(0), 0, 1), FirstOrderHold::constant(Eigen::VectorXd(0), 0, 1),
           Eigen::VectorXd()};
    const json& contacts = r.array(m["contacts"], key + ".contacts");
    for (size_t i = 0; i < contacts.size(); ++i) M.contacts.push_back(r.string(contacts[i], Reader::at(key + ".contacts", i)));
    multibody::ConstraintSet set;
    try {
      set = multibody::makeConstraintSet(model, M.contacts);
    } catch (const ArgumentError& e) {
      r.fail(key + ".contacts", e.what());
    }
    const int d = multibody::constraintRows(model, set);
    const std::string d_name = "d = " + std::to_string(d) + " (the constraint rows of the mode's set)";
    const Samples x = readSamples(r, m["state"], key + ".state", 2 * nq, "2 nq = " + std::to_string(2 * nq), true);
    const Samples u = readSamples(r, m["input"], key + ".input", nu, "nu = " + std::to_string(nu), false);
    const Samples f = readSamples(r, m["force"], key + ".force", d, d_name, false);
    M.knot_times = r.vector(m["knot_times"], key + ".knot_times", -1, "");
    for (Eigen::Index k = 1; k < M.knot_times.size(); ++k)
      if (!(M.knot_times(k) > M.knot_times(k - 1))) {
        std::ostringstream os;
        os.precision(17);
        os << M.knot_times(k) << " does not follow " << M.knot_times(k - 1) << ": knot times must be strictly increasing";
        r.fail(Reader::at(key + ".knot_times", k), os.str());
      }
    M.impulse = r.vector(m["impulse"], key + ".impulse", -1, "");
    if (M.impulse.size() != 0 && M.impulse.size() != d)
      r.fail(key + ".impulse", "has " + std::to_string(M.impulse.size()) + " numbers, expected 0 (no impact) or " + d_name);
    try {
      M.state = CubicHermiteSpline(x.times, x.values, x.slopes);
      M.input = FirstOrderHold(u.times, u.values);
      M.force = FirstOrderHold(f.times, f.values);
    } catch (const ArgumentError& e) {
      r.fail(key, e.what());
    }
    for (const char* k : {"start_time", "end_time"}) {
      if (!m[k].is_number()) r.fail(key + "." + k, "expected a number");
      const double t = m[k].get<double>(), want = k[0] == 's' ? M.startTime() : M.endTime();
      if (t != want) {
        std::ostringstream os;
        os.precision(17);
        os << t << " is not the state's " << (k[0] == 's' ? "first" : "last") << " time " << want;
        r.fail(key + "." + k, os.str());
      }
    }
    modes.push_back(std::move(M));
  }
  try {
    Trajectory plan(name, nq, nu, std::move(modes));
    plan.checkModel("loadTrajectory", model);
    return plan;
  } catch (const ArgumentError& e) {
    r.fail("modes", e.what());
  }
}

}  // namespace dircon::trajectory
