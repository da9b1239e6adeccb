// Schema and parser of the trajectory-optimisation experiment (see
// trajectory_config.h and experiments/README.md, "trajectory_optimization").
#include "experiment/trajectory_config.h"
#include "experiment/trajectory_size.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/error.h"
#include "transcription/periodic.h"
#include "experiment/runner.h"
#include "experiment/speed_sweep.h"
#include "multibody/kinematics.h"
#include "trajectory/trajectory_file.h"

namespace dircon::experiment {
namespace {

namespace mb = multibody;
namespace tr = transcription;
/// How far [m] below the terrain a contact may be at a mode's nominal pose.
constexpr double kPenetrationTolerance = 1e-6;
/// The largest |value| of a coordinate or velocity a config may give [m,
/// rad, m/s, rad/s]: far beyond any robot's range, small enough that the
/// dynamics stay finite (base_x = 1e300 made the accelerations NaN).
constexpr double kMaxStateMagnitude = 1e6;
/// How far [m|rad] a state from another plan may lie outside the joint
/// limits (that plan met them to its solver's bound relaxation).
constexpr double kPlanLimitTolerance = 1e-6;

/// An ArgumentError of buildTranscription tagged with the config key it concerns.
struct KeyedError : ArgumentError {
  KeyedError(std::string key_, const std::string& what) : ArgumentError(what), key(std::move(key_)) {}
  std::string key;
};

std::vector<ParamSpec> modeFields(bool with_name) {
  std::vector<ParamSpec> f;
  if (with_name) f.push_back(ParamSpec("name", ParamType::kString, "mode name (metric names, the trajectory file)").metricName());
  const auto opt = [&](ParamSpec s) { f.push_back(with_name ? s : s.optional()); };
  opt(ParamSpec("contacts", ParamType::kStrings, "active contacts (the model's loops are always active)").distinct());
  opt(ParamSpec("knots", ParamType::kInt, "knot count K >= 2").positive());
  opt(ParamSpec("h", ParamType::kDouble, "time step [s]: fixed, or the initial guess of a free one").positive());
  f.push_back(ParamSpec("h_bounds", ParamType::kDoubles, "[h_min, h_max] [s]: the time step is free").positive().optional());
  f.push_back(ParamSpec("duration_bounds", ParamType::kDoubles,
                        "[min, max] [s] of the mode's duration (K - 1) h: the time step is free")
                  .positive()
                  .optional());
  f.push_back(ParamSpec("q_nominal", ParamType::kMap, "coordinate -> value over the home pose [m|rad]").optional());
  f.push_back(ParamSpec("clearance", ParamType::kMap, "inactive contact -> minimum terrain gap at the middle knot [m]").optional());
  f.push_back(ParamSpec("friction", ParamType::kMap,
                        "active contact (or 'all') -> {mu, model: cone|polyhedron, facets}")
                  .optional());
  f.push_back(ParamSpec("surface_height", ParamType::kMap, "active contact -> height of its surface [m]").optional());
  f.push_back(ParamSpec("unilateral", ParamType::kBool, "lambda_n >= 0 (default true)").optional());
  return f;
}

std::vector<ParamSpec> frictionFields() {
  return {ParamSpec("mu", ParamType::kDouble, "Coulomb coefficient").positive(),
          ParamSpec("model", ParamType::kString, "exact cone or N_d-facet polyhedron").oneOf({"cone", "polyhedron"}),
          ParamSpec("facets", ParamType::kInt, "N_d of the polyhedron in 3D (default 4)").positive().optional()};
}

std::vector<ParamSpec> stateFields() {
  return {ParamSpec("at_rest", ParamType::kBool, "v = 0 (Rest::kAtRest)").optional(),
          ParamSpec("static", ParamType::kBool,
                    "v = 0 and vdot = fbar(x, u, lambda) = 0: statically stable (Rest::kStatic)")
              .optional(),
          ParamSpec("pose", ParamType::kString,
                    "nominal: q = the nominal pose (q_nominal over the home pose) of the mode at that knot "
                    "(the first mode for initial_state, the last for final_state), every coordinate")
              .oneOf({"nominal"})
              .optional(),
          ParamSpec("q", ParamType::kMap, "coordinate -> fixed value [m|rad]").optional(),
          ParamSpec("v", ParamType::kMap, "coordinate -> fixed velocity [m/s|rad/s]").optional(),
          ParamSpec("q_bounds", ParamType::kMap, "coordinate -> [min, max] at that knot [m|rad]").optional(),
          ParamSpec("from_trajectory", ParamType::kMap, "the whole state of a trajectory file at a time")
              .optional()
              .withFields({ParamSpec("file", ParamType::kString, "trajectory file, relative to the config file"),
                           ParamSpec("time", ParamType::kDouble, "t [s] in the plan (at a boundary: the later mode)")})};
}

Schema makeSchema() {
  return {
    ParamSpec("robot", ParamType::kRobot, "robot name or directory").metricName(),
    ParamSpec("terrain", ParamType::kMap, "the ground (default flat at z = 0)")
        .optional()
        .withFields({ParamSpec("kind", ParamType::kString).oneOf({"flat", "step"}),
                     ParamSpec("z0", ParamType::kDouble, "ground height [m] (default 0)").optional(),
                     ParamSpec("step_x", ParamType::kDouble, "world x of the riser [m] (step)").optional(),
                     ParamSpec("step_height", ParamType::kDouble, "rise of the step [m] (step)").optional()}),
    ParamSpec("methods", ParamType::kStrings, "transcriptions; the first is the primary, the others its comparison")
        .oneOf({"dircon", "backward_euler", "naive_hs", "baumgarte_hs"})
        .nonEmpty()
        .distinct(),
    ParamSpec("modes", ParamType::kMapList, "the contact-mode sequence, in time order")
        .nonEmpty()
        .distinctBy({"name"})
        .withFields(modeFields(true)),
    ParamSpec("mode_overrides", ParamType::kMap,
              "mode name -> fields replacing that mode's (mappings merge key by key); for tiers")
        .optional(),
    ParamSpec("limits", ParamType::kMap, "bounds from the model file (default both true)")
        .optional()
        .withFields({ParamSpec("joints", ParamType::kBool).optional(), ParamSpec("torques", ParamType::kBool).optional()}),
    ParamSpec("costs", ParamType::kMap, "running costs (each optional, default 0)")
        .withFields({ParamSpec("effort", ParamType::kMap, "w * integral of u^T R u dt")
                         .optional()
                         .withFields({ParamSpec("weight", ParamType::kDouble).nonNegative(),
                                      ParamSpec("R", ParamType::kMap, "actuated joint -> R_ii (default 1)").optional()}),
                     ParamSpec("acceleration", ParamType::kDouble, "w * integral of |vdot|^2 dt (paper: 1e-4)")
                         .nonNegative()
                         .optional(),
                     ParamSpec("force_regularization", ParamType::kDouble, "w * integral of |lambda|^2 dt + w |Lambda|^2")
                         .nonNegative()
                         .optional()}),
    ParamSpec("forward_coordinate", ParamType::kString, "distance, average speed and COT along it (e.g. base_x)")
        .optional(),
    ParamSpec("periodic", ParamType::kMap, "x_0 = M x_end up to forward translation (transcription/periodic.h)")
        .optional()
        .withFields({ParamSpec("mirror", ParamType::kString, "model: the model file's mirror map; identity")
                         .oneOf({"model", "identity"}),
                     ParamSpec("forward_coordinates", ParamType::kStrings, "coordinates left free (e.g. [base_x])")}),
    ParamSpec("min_average_speed", ParamType::kDouble, "[m/s] along forward_coordinate over the sequence")
        .nonNegative()
        .optional(),
    ParamSpec("speed_sweep", ParamType::kDoubles,
              "[m/s] ascending: solve once per speed with it as min_average_speed (experiment/speed_sweep.h)")
        .optional(),
    ParamSpec("total_duration_bounds", ParamType::kDoubles, "[min, max] [s] of the whole sequence")
        .nonNegative()
        .optional(),
    ParamSpec("coordinate_bounds", ParamType::kMap,
              "coordinate -> [min, max] at every knot of every mode [m|rad], within the model's joint limits")
        .optional(),
    ParamSpec("initial_state", ParamType::kMap, "constraints on x at the first knot").optional().withFields(stateFields()),
    ParamSpec("final_state", ParamType::kMap, "constraints on x at the last knot").optional().withFields(stateFields()),
    ParamSpec("initial_guess", ParamType::kMap, "paper §V: nominal pose, white-noise inputs")
        .withFields({ParamSpec("input_amplitude", ParamType::kDouble, "std. dev. of u [N m|N]").nonNegative(),
                     ParamSpec("states", ParamType::kString,
                               "nominal: each mode's nominal pose (default, §V); keyframes: from each mode's "
                               "nominal pose to the next's (transcription::seedKeyframeGuess)")
                         .oneOf({"nominal", "keyframes"})
                         .optional(),
                     ParamSpec("from_method", ParamType::kMap,
                               "method -> another of `methods` whose best plan of this run seeds it "
                               "(plus the seed's input noise; transcription::seedFromPlan)")
                         .optional()}),
    ParamSpec("seeds", ParamType::kInt, "K seeded initial guesses per method").positive(),
    ParamSpec("workers", ParamType::kInt, "worker processes (0: one per core); never changes the metrics")
        .nonNegative()
        .optional(),
    ParamSpec("solver", ParamType::kMap, "Ipopt options")
        .withFields({ParamSpec("tol", ParamType::kDouble).positive(),
                     ParamSpec("constr_viol_tol", ParamType::kDouble).positive(),
                     ParamSpec("max_iter", ParamType::kInt).positive(),
                     ParamSpec("max_cpu_time", ParamType::kDouble, "[s] per sub-run").positive(),
                     ParamSpec("hessian", ParamType::kString).oneOf({"limited_memory", "exact"}).optional(),
                     ParamSpec("limited_memory_max_history", ParamType::kInt, "L-BFGS pairs (default 6)")
                         .positive()
                         .optional(),
                     ParamSpec("accept_acceptable", ParamType::kBool,
                               "count Solved_To_Acceptable_Level as a success (default false)")
                         .optional(),
                     ParamSpec("bound_relax_factor", ParamType::kDouble,
                               "Ipopt's bound relaxation (default 0: active bounds stay exact; Ipopt's own default is 1e-8)")
                         .nonNegative()
                         .optional(),
                     ParamSpec("variable_scaling", ParamType::kMap,
                               "Ipopt iterates on scaled forces/impulses and inputs (Transcription::variableScaling)")
                         .optional()
                         .withFields({ParamSpec("forces", ParamType::kDouble, "scale of λ, λ̄, Λ (e.g. 1/(M g))").positive(),
                                      ParamSpec("inputs", ParamType::kDouble, "scale of u (e.g. 1/torque limit)")
                                          .positive()})}),
    ParamSpec("success_violation", ParamType::kDouble, "largest constraint violation of a success (default 1e-6)")
        .positive()
        .optional(),
    auditParamSpec(),
    guardsParamSpec(),
    gaitParamSpec(),
    gaitBoundsParamSpec(),
    refinementParamSpec(),
    ParamSpec("open_loop", ParamType::kMap, "IDA replay of each method's best plan (absent: not run)")
        .optional()
        .withFields({ParamSpec("rtol", ParamType::kDouble).positive(),
                     ParamSpec("atol", ParamType::kDouble, "(default rtol)").positive().optional()}),
  };
}

/// The path of a list entry itself, e.g. "params.modes[1]" (from one of its keys).
std::string entryPath(const Config& entry, const std::string& key) {
  const std::string p = entry.keyPath(key);
  return p.substr(0, p.size() - key.size() - 1);
}

[[noreturn]] void failAt(const Config& c, const std::string& path, const std::string& what) {
  throw InputError(c.file() + ": " + path + ": " + what);
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// A coordinate value or velocity `m.key`, at most kMaxStateMagnitude in magnitude.
double stateValue(const Config& m, const std::string& key) {
  const double v = m.getDouble(key);
  if (!(std::abs(v) <= kMaxStateMagnitude))
    m.invalid(key, "", num(v) + " is beyond +-" + num(kMaxStateMagnitude) +
                           " (m, rad, m/s, rad/s): no robot state is this large, and the dynamics overflow");
  return v;
}

/// "" if q_i = value is within the model's joint limits (widened by
/// `tolerance`), else why not.
std::string outsideLimits(const mb::Model& model, int i, double value, double tolerance = 0.0) {
  if (value >= model.q_lower(i) - tolerance && value <= model.q_upper(i) + tolerance) return "";
  return num(value) + " is outside the joint limits [" + num(model.q_lower(i)) + ", " + num(model.q_upper(i)) +
         "] of '" + model.coordinateNames()[i] + "' of robot '" + model.name +
         "' (limits: {joints: false} lifts them)";
}

/// Coordinate i's value `m.key`: a stateValue within the joint limits while they are imposed.
double coordinateValue(const Config& m, const std::string& key, const mb::Model& model, int i, bool joint_limits) {
  const double v = stateValue(m, key);
  const std::string outside = joint_limits ? outsideLimits(model, i, v) : "";
  if (!outside.empty()) m.invalid(key, "", outside);
  return v;
}

/// A mapping name -> number (e.g. q_nominal), every value read.
std::map<std::string, double> numberMap(const Config& c, const std::string& key) {
  std::map<std::string, double> out;
  if (!c.has(key)) return out;
  const Config m = c.child(key);
  for (const auto& k : m.keys()) out[k] = m.getDouble(k);
  return out;
}

int coordinateIndex(const mb::Model& model, const Config& c, const std::string& key, const std::string& name,
                    const std::string& suffix = "") {
  const auto names = model.coordinateNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    c.invalid(key, suffix, "robot '" + model.name + "' has no coordinate '" + name + "' (coordinates: " + known + ")");
  }
  return static_cast<int>(it - names.begin());
}

void checkContact(const mb::Model& model, const Config& c, const std::string& key, const std::string& name,
                  const std::string& suffix) {
  for (const auto& contact : model.contacts)
    if (contact.name == name) return;
  std::string known;
  for (const auto& contact : model.contacts) known += (known.empty() ? "" : ", ") + contact.name;
  c.invalid(key, suffix, "robot '" + model.name + "' has no contact '" + name + "' (contacts: " + known + ")");
}

/// [min, max] with 0 <= min <= max.
std::pair<double, double> bounds(const Config& c, const std::string& key) {
  const auto b = c.getDoubles(key, Sign::kNonNegative);
  if (b.size() != 2) c.invalid(key, "", "expected [min, max], got " + std::to_string(b.size()) + " numbers");
  if (b[0] > b[1]) c.invalid(key, "", "min " + std::to_string(b[0]) + " > max " + std::to_string(b[1]));
  return {b[0], b[1]};
}

/// A mapping coordinate -> [min, max] (any sign, min <= max), e.g. coordinate_bounds.
std::map<int, std::pair<double, double>> coordinateBounds(const mb::Model& model, const Config& c, const std::string& key) {
  std::map<int, std::pair<double, double>> out;
  if (!c.has(key)) return out;
  const Config m = c.child(key);
  for (const auto& k : m.keys()) {
    const int i = coordinateIndex(model, m, k, k);
    const auto b = m.getDoubles(k);
    if (b.size() != 2) m.invalid(k, "", "expected [min, max], got " + std::to_string(b.size()) + " numbers");
    if (b[0] > b[1]) m.invalid(k, "", "min " + std::to_string(b[0]) + " > max " + std::to_string(b[1]));
    if (b[0] > kMaxStateMagnitude || b[1] < -kMaxStateMagnitude)
      m.invalid(k, "", "[" + num(b[0]) + ", " + num(b[1]) + "] lies beyond +-" + num(kMaxStateMagnitude) +
                           " (m, rad): no robot state is this large, and the dynamics overflow");
    out[i] = {b[0], b[1]};
  }
  return out;
}

/// One mode's fields: its entry in `modes`, with mode_overrides.<name> over it.
struct ModeView {
  Config entry;
  std::optional<Config> over;
  /// The Config that holds `key` last (override first); reads the entry's too.
  const Config& pick(const std::string& key) const { return over && over->has(key) ? *over : entry; }
  bool has(const std::string& key) const { return entry.has(key) || (over && over->has(key)); }
  /// Mapping fields merge key by key; every key of both is read.
  template <class Read>
  void forEachInMap(const std::string& key, Read read) const {
    for (const Config* c : {&entry, over ? &*over : nullptr}) {
      if (!c || !c->has(key)) continue;
      const Config m = c->child(key);
      for (const auto& k : m.keys()) read(m, k);
    }
  }
};

tr::ModeSpec parseMode(const mb::Model& model, const ModeView& v, const mb::Terrain& terrain, bool joint_limits) {
  tr::ModeSpec s;
  s.name = v.entry.getString("name");
  const auto readScalar = [&](const std::string& key, auto get) {
    if (v.over && v.over->has(key) && v.entry.has(key)) get(v.entry);  // read (and check) the replaced value too
    return get(v.pick(key));
  };
  const auto contacts = readScalar("contacts", [](const Config& c) { return c.getStrings("contacts"); });
  for (size_t i = 0; i < contacts.size(); ++i)
    checkContact(model, v.pick("contacts"), "contacts", contacts[i], "[" + std::to_string(i) + "]");
  s.contacts = contacts;
  s.num_knots = readScalar("knots", [](const Config& c) { return c.getInt("knots", Sign::kPositive); });
  if (s.num_knots < 2) v.pick("knots").invalid("knots", "", "a mode needs at least 2 knots, got " + std::to_string(s.num_knots));
  s.h = readScalar("h", [](const Config& c) { return c.getDouble("h", Sign::kPositive); });
  const bool hb = v.has("h_bounds"), db = v.has("duration_bounds");
  if (hb && db) v.pick("duration_bounds").invalid("duration_bounds", "", "give h_bounds or duration_bounds, not both");
  if (hb || db) {
    const std::string key = hb ? "h_bounds" : "duration_bounds";
    auto [lo, hi] = readScalar(key, [&](const Config& c) { return bounds(c, key); });
    if (db) lo /= (s.num_knots - 1), hi /= (s.num_knots - 1);
    if (!(lo > 0.0)) v.pick(key).invalid(key, "[0]", "must be positive");
    if (s.h < lo || s.h > hi)
      v.pick("h").invalid("h", "", "the initial time step " + std::to_string(s.h) + " s is outside " + key +
                                       " (h in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] s)");
    s.free_time_step = true;
    s.h_min = lo;
    s.h_max = hi;
  }
  const auto active = [&](const std::string& c) { return std::count(s.contacts.begin(), s.contacts.end(), c) > 0; };
  s.q_nominal = model.q_home;
  v.forEachInMap("q_nominal", [&](const Config& m, const std::string& k) {
    const int i = coordinateIndex(model, m, k, k);
    s.q_nominal(i) = coordinateValue(m, k, model, i, joint_limits);
  });
  v.forEachInMap("clearance", [&](const Config& m, const std::string& k) {
    checkContact(model, m, k, k, "");
    if (active(k)) m.invalid(k, "", "contact '" + k + "' is active in mode '" + s.name + "': clearance is for swing contacts");
    s.clearance[k] = m.getDouble(k, Sign::kNonNegative);
  });
  v.forEachInMap("surface_height", [&](const Config& m, const std::string& k) {
    checkContact(model, m, k, k, "");
    if (!active(k)) m.invalid(k, "", "contact '" + k + "' is not active in mode '" + s.name + "'");
    s.surface_height[k] = m.getDouble(k);
  });
  std::optional<tr::ContactFriction> all;
  std::map<std::string, tr::ContactFriction> each;
  v.forEachInMap("friction", [&](const Config& m, const std::string& k) {
    const Config f = m.child(k);
    f.validate(frictionFields(), "friction entry");
    tr::ContactFriction cf;
    cf.mu = f.getDouble("mu", Sign::kPositive);
    cf.model = f.getString("model") == "cone" ? tr::FrictionModel::kCone : tr::FrictionModel::kPolyhedral;
    if (f.has("facets")) cf.facets = f.getInt("facets", Sign::kPositive);
    if (cf.facets > kMaxFacets)
      f.invalid("facets", "", "at most " + std::to_string(kMaxFacets) + " (kMaxFacets); use model: cone for the exact cone");
    if (cf.model == tr::FrictionModel::kPolyhedral && model.pointDim() == 3 && cf.facets < 3)
      f.invalid("facets", "", "a polyhedron in 3D needs at least 3 facets");
    if (k == "all") {
      all = cf;
      return;
    }
    checkContact(model, m, k, k, "");
    if (!active(k)) m.invalid(k, "", "contact '" + k + "' is not active in mode '" + s.name + "'");
    each[k] = cf;
  });
  for (const auto& c : s.contacts) {
    if (each.count(c)) s.friction[c] = each[c];
    else if (all) s.friction[c] = *all;
  }
  if (v.has("unilateral")) s.unilateral = readScalar("unilateral", [](const Config& c) { return c.getBool("unilateral"); });
  // The nominal pose must not put any contact into the terrain.
  mb::Data<double> d(model);
  mb::forwardKinematics(model, d, s.q_nominal);
  for (const auto& contact : model.contacts) {
    const double gap = terrain.gap<double>(mb::pointPosition(d, contact));
    if (gap < -kPenetrationTolerance)
      failAt(v.entry, v.has("q_nominal") ? v.pick("q_nominal").keyPath("q_nominal") : entryPath(v.entry, "name"),
             "the nominal pose of mode '" + s.name + "' (home pose with q_nominal over it) puts contact '" +
                 contact.name + "' " + std::to_string(-gap) + " m below the terrain (" + terrain.describe() + ")");
  }
  return s;
}

mb::Terrain parseTerrain(const Config& cfg) {
  if (!cfg.has("terrain")) return mb::Terrain::flat();
  const Config t = cfg.child("terrain");
  const double z0 = t.has("z0") ? t.getDouble("z0") : 0.0;
  if (t.getString("kind") == "flat") {
    for (const char* k : {"step_x", "step_height"})
      if (t.has(k)) t.invalid(k, "", "only a step terrain has this key");
    return mb::Terrain::flat(z0);
  }
  for (const char* k : {"step_x", "step_height"})
    if (!t.has(k)) failAt(t, t.keyPath("kind"), std::string("a step terrain needs '") + k + "'");
  return mb::Terrain::step(t.getDouble("step_x"), t.getDouble("step_height"), z0);
}

/// The state of from_trajectory: within the joint limits (to the plan's
/// tolerance) and kMaxStateMagnitude, where the q and v entries do not replace it.
void checkPlanState(const TrajectoryProblem& p, const StateConstraint& s, const Config& f) {
  const int n = p.model.nq();
  for (int i = 0; i < 2 * n; ++i) {
    if ((i < n ? s.q : s.v).count(i % n)) continue;
    const std::string what = i < n ? "q" : "v";
    const std::string name = what + "(" + p.model.coordinateNames()[i % n] + ")";
    const double value = (*s.x)(i);
    if (!(std::abs(value) <= kMaxStateMagnitude))
      f.invalid("file", "", "the plan's " + name + " = " + num(value) + " is beyond +-" + num(kMaxStateMagnitude));
    const std::string outside =
        i < n && p.options.joint_limits ? outsideLimits(p.model, i, value, kPlanLimitTolerance) : "";
    if (!outside.empty()) f.invalid("file", "", "the plan's " + what + ": " + outside);
  }
}

/// pose: nominal: every coordinate of q fixed at the nominal pose of the mode
/// at that knot; refused by key beside q entries or from_trajectory. At rest
/// the whole state (q_nominal, 0) is known: as the whole first state
/// (TranscriptionOptions::initial_state) the transcription checks it on the
/// first mode's manifold and drops the contact rows it makes constant, which
/// otherwise leave rows without a free variable (measured on the climb:
/// Restoration_Failed at a feasible point from 2 of 2 seeds; results/README.md).
void parseNominalPose(const Config& c, const transcription::ModeSpec& mode, StateConstraint& s) {
  if (!c.has("pose") || c.getString("pose") != "nominal") return;
  if (c.has("q") && !c.child("q").keys().empty())
    c.child("q").invalid(c.child("q").keys().front(), "",
                         "pose: nominal already fixes every coordinate (mode '" + mode.name + "'); drop q or pose");
  if (c.has("from_trajectory")) c.invalid("from_trajectory", "", "pose: nominal already fixes q; give one of them");
  for (int i = 0; i < mode.q_nominal.size(); ++i) s.q[i] = mode.q_nominal(i);
  if (!s.at_rest && !s.is_static) return;
  s.x = Eigen::VectorXd::Zero(2 * mode.q_nominal.size());
  s.x->head(mode.q_nominal.size()) = mode.q_nominal;
}

StateConstraint parseState(const Config& cfg, const std::string& key, const TrajectoryProblem& p) {
  StateConstraint s;
  if (!cfg.has(key)) return s;
  const Config c = cfg.child(key);
  if (c.has("at_rest")) s.at_rest = c.getBool("at_rest");
  if (c.has("static")) s.is_static = c.getBool("static");
  if (s.at_rest && s.is_static) c.invalid("static", "", "static already holds the robot at rest; drop at_rest");
  for (const char* part : {"q", "v"}) {
    if (!c.has(part)) continue;
    const Config m = c.child(part);
    for (const auto& k : m.keys()) {
      const int i = coordinateIndex(p.model, m, k, k);
      if (part[0] == 'q') s.q[i] = coordinateValue(m, k, p.model, i, p.options.joint_limits);
      else s.v[i] = stateValue(m, k);
    }
  }
  parseNominalPose(c, key == "initial_state" ? p.modes.front() : p.modes.back(), s);
  if ((s.at_rest || s.is_static) && !s.v.empty()) c.invalid("v", "", "at_rest / static already fix every velocity at 0");
  s.q_bounds = coordinateBounds(p.model, c, "q_bounds");
  for (const auto& [i, b] : s.q_bounds)
    if (s.q.count(i))
      c.child("q_bounds").invalid(p.model.coordinateNames()[i], "", "the coordinate is also fixed by q or pose; give one of them");
  if (c.has("from_trajectory")) {
    if (s.at_rest || s.is_static)
      c.invalid("from_trajectory", "", "fixes the whole state (q and v may override entries of it); drop at_rest / static");
    const Config f = c.child("from_trajectory");
    const std::filesystem::path file = std::filesystem::path(c.file()).parent_path() / f.getString("file");
    const double t = f.getDouble("time");
    try {
      const trajectory::Trajectory plan = trajectory::loadTrajectory(file, p.model_file);
      if (t < plan.startTime() || t > plan.endTime())
        f.invalid("time", "", "t = " + std::to_string(t) + " s is outside the plan's [" + std::to_string(plan.startTime()) +
                                  ", " + std::to_string(plan.endTime()) + "] s");
      s.x = plan.state(t);
    } catch (const InputError& e) {
      failAt(f, f.keyPath("file"), e.what());
    } catch (const ArgumentError& e) {
      failAt(f, f.keyPath("file"), e.what());
    }
    checkPlanState(p, s, f);
  }
  return s;
}

void parseSolver(const Config& cfg, TrajectoryProblem& p) {
  const Config sc = cfg.child("solver");
  p.ipopt.tol = sc.getDouble("tol", Sign::kPositive);
  p.ipopt.constr_viol_tol = sc.getDouble("constr_viol_tol", Sign::kPositive);
  p.ipopt.max_iter = sc.getInt("max_iter", Sign::kPositive);
  p.ipopt.max_cpu_time = sc.getDouble("max_cpu_time", Sign::kPositive);
  if (sc.has("hessian")) p.ipopt.hessian_approximation = sc.getString("hessian") == "exact" ? "exact" : "limited-memory";
  if (sc.has("limited_memory_max_history"))
    p.ipopt.limited_memory_max_history = sc.getInt("limited_memory_max_history", Sign::kPositive);
  if (sc.has("accept_acceptable")) p.accept_acceptable = sc.getBool("accept_acceptable");
  if (sc.has("bound_relax_factor")) p.ipopt.bound_relax_factor = sc.getDouble("bound_relax_factor", Sign::kNonNegative);
  if (sc.has("variable_scaling")) {
    const Config vs = sc.child("variable_scaling");
    p.variable_scaling = std::make_pair(vs.getDouble("forces", Sign::kPositive), vs.getDouble("inputs", Sign::kPositive));
  }
}

void parseCosts(const Config& cfg, TrajectoryProblem& p) {
  const Config c = cfg.child("costs");
  p.effort_R = Eigen::VectorXd::Ones(p.model.nu());
  if (c.has("effort")) {
    const Config e = c.child("effort");
    p.effort_weight = e.getDouble("weight", Sign::kNonNegative);
    for (const auto& [joint, r] : numberMap(e, "R")) {
      const int i = coordinateIndex(p.model, e.child("R"), joint, joint);
      int input = -1;  // the input that drives coordinate i (B is a selection)
      for (int a = 0; a < p.model.nu(); ++a)
        if (p.model.B(i, a) != 0.0) input = a;
      if (input < 0) e.child("R").invalid(joint, "", "'" + joint + "' is not actuated");
      if (!(r >= 0.0)) e.child("R").invalid(joint, "", "R must be >= 0");
      p.effort_R(input) = r;
    }
  }
  if (c.has("acceleration")) p.acceleration_weight = c.getDouble("acceleration", Sign::kNonNegative);
  if (c.has("force_regularization")) p.force_regularization = c.getDouble("force_regularization", Sign::kNonNegative);
  if (p.effort_weight == 0.0 && p.acceleration_weight == 0.0 && p.force_regularization == 0.0)
    failAt(c, cfg.keyPath("costs"), "every cost weight is 0: nothing to optimise");
}

/// The config key of a Transcription error: "mode '<name>' ..." -> that mode's entry.
std::string keyOf(const std::string& what, const std::vector<Config>& entries, const std::vector<tr::ModeSpec>& modes,
                  const Config& cfg) {
  for (size_t i = 0; i < modes.size(); ++i)
    if (what.rfind("mode '" + modes[i].name + "'", 0) == 0) return entryPath(entries[i], "name");
  return cfg.keyPath("modes");
}

}  // namespace

const Schema& trajectoryOptimizationSchema() {
  static const Schema schema = makeSchema();  // on first use: registration runs during static initialisation
  return schema;
}

namespace {
/// A from_trajectory state with the q and v entries of the constraint over it.
Eigen::VectorXd withOverrides(const StateConstraint& s) {
  Eigen::VectorXd x = *s.x;
  const auto n = x.size() / 2;
  for (const auto& [i, value] : s.q) x(i) = value;
  for (const auto& [i, value] : s.v) x(n + i) = value;
  return x;
}
}  // namespace

std::unique_ptr<tr::Transcription> buildTranscription(const TrajectoryProblem& p, tr::Method method) {
  return buildTranscription(p, method, p.modes);
}

std::unique_ptr<tr::Transcription> buildTranscription(const TrajectoryProblem& p, tr::Method method,
                                                      const std::vector<tr::ModeSpec>& modes) {
  tr::TranscriptionOptions opt = p.options;
  opt.method = method;
  // The whole first state (from_trajectory, q and v over it): fixed and checked by the transcription.
  if (p.initial.x) opt.initial_state = withOverrides(p.initial);
  auto T = std::make_unique<tr::Transcription>(p.model, modes, opt);
  if (p.effort_weight > 0) T->addEffortCost(p.effort_R, p.effort_weight);
  if (p.acceleration_weight > 0) T->addAccelerationCost(p.acceleration_weight);
  if (p.force_regularization > 0) T->addForceRegularization(p.force_regularization);
  try {
    if (p.periodic_mirror) tr::addPeriodicity(*T, *p.periodic_mirror, p.periodic_forward);
  } catch (const ArgumentError& e) {
    throw KeyedError("periodic", e.what());
  }
  if (p.min_average_speed) T->addAverageSpeedBound(p.forward_coordinate, *p.min_average_speed);
  try {
    if (p.total_duration) T->addDurationBound(p.total_duration->first, p.total_duration->second);
  } catch (const ArgumentError& e) {
    throw KeyedError("total_duration_bounds", e.what());
  }
  try {
    if (!p.gait.bounds.empty()) tr::addGaitBounds(*T, p.gait.bounds);
  } catch (const ArgumentError& e) {
    throw KeyedError("gait_bounds", e.what());
  }
  const auto pin = [&](int index, double value) {
    T->problem().setBounds(index, value, value);
    T->problem().setInitialGuess(index, value);
  };
  // Bounds [lo, hi] on coordinate i at knot k of a mode, within those it has.
  const auto narrow = [&](int index, std::pair<double, double> b, const std::string& key, const std::string& name) {
    const double lo = std::max(b.first, T->problem().variableLower()(index));
    const double hi = std::min(b.second, T->problem().variableUpper()(index));
    if (lo > hi)
      throw KeyedError(key, "'" + name + "': [" + std::to_string(b.first) + ", " + std::to_string(b.second) +
                                "] does not meet the bounds it already has (joint limits, or a fixed value: [" +
                                std::to_string(T->problem().variableLower()(index)) + ", " +
                                std::to_string(T->problem().variableUpper()(index)) + "])");
    T->problem().setBounds(index, lo, hi);
    const double guess = T->problem().initialGuess()(index);
    if (guess < lo || guess > hi) T->problem().setInitialGuess(index, std::clamp(guess, lo, hi));
  };
  const auto names = p.model.coordinateNames();
  const auto constrain = [&](const StateConstraint& s, int mode, int k) {
    const tr::ModeLayout& L = T->layout(mode);
    if (s.x) {  // the whole state, with the q and v entries over it
      if (mode == 0 && k == 0) return;  // the first state: TranscriptionOptions::initial_state
      T->fixState(mode, k, withOverrides(s));
      return;
    }
    for (const auto& [i, value] : s.q) pin(L.x[k] + i, value);
    for (const auto& [i, value] : s.v) pin(L.x[k] + L.n + i, value);
  };
  const auto bound = [&](const StateConstraint& s, int mode, int k, const std::string& key) {
    for (const auto& [i, b] : s.q_bounds) narrow(T->layout(mode).x[k] + i, b, key + ".q_bounds", names[i]);
  };
  constrain(p.initial, 0, 0);
  constrain(p.final, T->numModes() - 1, T->layout(T->numModes() - 1).K - 1);
  bound(p.initial, 0, 0, "initial_state");
  bound(p.final, T->numModes() - 1, T->layout(T->numModes() - 1).K - 1, "final_state");
  // After the fixed values, so that a bound missing one is refused.
  for (int j = 0; j < T->numModes(); ++j)
    for (int k = 0; k < T->layout(j).K; ++k)
      for (const auto& [i, b] : p.coordinate_bounds) narrow(T->layout(j).x[k] + i, b, "coordinate_bounds", names[i]);
  return T;
}

namespace {

/// initial_guess.from_method: method -> source method, both in `methods`, the
/// source seeded at random (no chains, so the order of the solves is fixed).
void parseSeedFromMethod(const Config& guess, TrajectoryProblem& p) {
  if (!guess.has("from_method")) return;
  const Config f = guess.child("from_method");
  auto listed = [&](const std::string& key, const std::string& name) {
    tr::Method m = tr::Method::kDircon;
    try {
      m = tr::parseMethod(name);
    } catch (const ArgumentError& e) {
      f.invalid(key, "", e.what());
    }
    if (std::find(p.methods.begin(), p.methods.end(), m) == p.methods.end())
      f.invalid(key, "", "method '" + name + "' is not in methods");
    return m;
  };
  for (const auto& name : f.keys()) {
    const tr::Method target = listed(name, name), source = listed(name, f.getString(name));
    if (source == target) f.invalid(name, "", "a method cannot be seeded from its own plan");
    p.seed_from_method[target] = source;
  }
  for (const auto& [target, source] : p.seed_from_method)
    if (p.seed_from_method.count(source))
      f.invalid(tr::toString(target), "",
                "its source '" + tr::toString(source) + "' is itself seeded from a plan; seed it from a randomly seeded method");
}

}  // namespace

TrajectoryProblem parseTrajectoryProblem(const Config& cfg) {
  TrajectoryProblem p;
  const std::string robot = cfg.getRobot("robot");
  p.robot = cfg.robotName(robot);
  p.model_file = cfg.robotModelFile(robot);
  p.model = mb::loadModel(p.model_file);
  for (const auto& m : cfg.getStrings("methods")) p.methods.push_back(tr::parseMethod(m));
  p.options.terrain = parseTerrain(cfg);
  if (cfg.has("limits")) {
    const Config l = cfg.child("limits");
    if (l.has("joints")) p.options.joint_limits = l.getBool("joints");
    if (l.has("torques")) p.options.torque_limits = l.getBool("torques");
  }
  // Modes, with mode_overrides.<name> over their entries.
  const std::vector<Config> entries = cfg.children("modes");
  std::map<std::string, Config> overrides;
  if (cfg.has("mode_overrides")) {
    const Config o = cfg.child("mode_overrides");
    for (const auto& name : o.keys()) {
      const bool known = std::any_of(entries.begin(), entries.end(),
                                     [&](const Config& e) { return e.getString("name") == name; });
      if (!known) o.invalid(name, "", "no mode named '" + name + "' in modes");
      o.child(name).validate(modeFields(false), "mode_overrides entry");
      overrides.emplace(name, o.child(name));
    }
  }
  std::vector<ModeView> views;
  for (const Config& e : entries) {
    ModeView v{e, std::nullopt};
    const auto it = overrides.find(e.getString("name"));
    if (it != overrides.end()) v.over = it->second;
    p.modes.push_back(parseMode(p.model, v, p.options.terrain, p.options.joint_limits));
    views.push_back(v);
  }
  parseCosts(cfg, p);
  if (cfg.has("forward_coordinate")) {
    p.forward_coordinate = cfg.getString("forward_coordinate");
    p.forward_index = coordinateIndex(p.model, cfg, "forward_coordinate", p.forward_coordinate);
  }
  if (cfg.has("periodic")) {
    const Config per = cfg.child("periodic");
    if (per.getString("mirror") == "model") {
      if (!p.model.mirror)
        per.invalid("mirror", "", "robot '" + p.model.name + "' declares no mirror map (model file `mirror:`); "
                                  "add one or write mirror: identity");
      p.periodic_mirror = *p.model.mirror;
    } else {
      p.periodic_mirror = mb::MirrorMap::identity(p.model.nq());
    }
    try {
      p.periodic_mirror->validate(p.model, per.keyPath("mirror"));
    } catch (const ArgumentError& e) {
      per.invalid("mirror", "", e.what());
    }
    p.periodic_forward = per.getStrings("forward_coordinates");
    for (size_t i = 0; i < p.periodic_forward.size(); ++i)
      coordinateIndex(p.model, per, "forward_coordinates", p.periodic_forward[i], "[" + std::to_string(i) + "]");
  }
  if (cfg.has("min_average_speed")) {
    if (p.forward_index < 0) cfg.invalid("min_average_speed", "", "needs forward_coordinate");
    p.min_average_speed = cfg.getDouble("min_average_speed", Sign::kNonNegative);
  }
  p.speed_sweep = parseSpeedSweep(cfg, p.forward_index);
  if (cfg.has("total_duration_bounds")) p.total_duration = bounds(cfg, "total_duration_bounds");
  p.coordinate_bounds = coordinateBounds(p.model, cfg, "coordinate_bounds");
  p.initial = parseState(cfg, "initial_state", p);
  p.final = parseState(cfg, "final_state", p);
  // At rest (v = 0) and static (also v̇ = f̄ = 0): the transcription's Rest conditions.
  const auto rest = [](const StateConstraint& s) {
    return s.is_static ? tr::Rest::kStatic : s.at_rest ? tr::Rest::kAtRest : tr::Rest::kFree;
  };
  p.modes.front().start_rest = rest(p.initial);
  p.modes.back().end_rest = rest(p.final);
  p.input_amplitude = cfg.child("initial_guess").getDouble("input_amplitude", Sign::kNonNegative);
  const Config guess = cfg.child("initial_guess");
  p.keyframe_guess = guess.has("states") && guess.getString("states") == "keyframes";
  parseSeedFromMethod(guess, p);
  p.seeds = cfg.getInt("seeds", Sign::kPositive);
  if (p.seeds > kMaxSeeds) cfg.invalid("seeds", "", "at most " + std::to_string(kMaxSeeds) + " per method (kMaxSeeds)");
  p.workers = cfg.has("workers") ? cfg.getInt("workers", Sign::kNonNegative) : 0;
  parseSolver(cfg, p);
  if (cfg.has("success_violation")) p.success_violation = cfg.getDouble("success_violation", Sign::kPositive);
  if (cfg.has("open_loop")) {
    const Config o = cfg.child("open_loop");
    reference::IdaOptions ida;
    ida.rtol = o.getDouble("rtol", Sign::kPositive);
    ida.atol = o.has("atol") ? o.getDouble("atol", Sign::kPositive) : ida.rtol;
    p.open_loop = ida;
  }
  parseGuards(cfg, p.options);  // audit_config.h
  p.audit = parseAuditConfig(cfg);
  p.gait = parseGaitConfig(cfg, p.model);  // gait_config.h
  if (const auto big = nlpSizeExcess(p)) views[big->mode].pick("knots").invalid("knots", "", big->what);
  p.refinement = parseRefinement(cfg, p);  // refinement_config.h
  // Everything the Transcription checks (touchdowns at the nominal pose,
  // ranks, friction, guards), per method, before any solve.
  for (tr::Method method : p.methods) {
    try {
      buildTranscription(p, method);
    } catch (const KeyedError& e) {
      failAt(cfg, cfg.keyPath(e.key), e.what());
    } catch (const ArgumentError& e) {
      failAt(cfg, keyOf(e.what(), entries, p.modes, cfg), e.what());
    }
  }
  return p;
}

TrajectoryProblem loadTrajectoryProblem(const std::string& path, const std::string& tier,
                                        const std::vector<std::string>& robots) {
  const ExperimentFile file = ExperimentFile::load(path, robotSearchPath(robots));
  if (file.kind() != "trajectory_optimization")
    throw InputError(path + ": experiment: '" + file.kind() + "' is not trajectory_optimization");
  const Config cfg = file.tier(tier);
  cfg.validate(trajectoryOptimizationSchema(), "experiment 'trajectory_optimization'");
  return parseTrajectoryProblem(cfg);
}

}  // namespace dircon::experiment
