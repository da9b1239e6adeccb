#include "experiment/tracking_config.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "experiment/plan_source.h"
#include "trajectory/trajectory_file.h"

namespace dircon::experiment {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

Schema makeSchema() {
  return {
      ParamSpec("robot", ParamType::kRobot, "the robot the plan is for").metricName(),
      ParamSpec("plan", ParamType::kString, "trajectory file of one step of a periodic gait, relative to the config file"),
      ParamSpec("forward_coordinate", ParamType::kString, "coordinate the gait advances along (e.g. base_x)"),
      ParamSpec("steps", ParamType::kInt, "steps to run: the plan mirrored step to step").positive(),
      ParamSpec("controllers", ParamType::kStrings, "control laws, each run from the plan's start state")
          .oneOf({"qp", "tvlqr", "open_loop"})
          .nonEmpty()
          .distinct(),
      ParamSpec("control_rate", ParamType::kDouble, "Hz, controller samples with zero-order hold").positive(),
      ParamSpec("lqr", ParamType::kMap, "diagonal LQR weights (paper eq. 17); Q_f = Q")
          .withFields({ParamSpec("position_weight", ParamType::kDouble).positive(),
                       ParamSpec("velocity_weight", ParamType::kDouble).positive(),
                       ParamSpec("input_weight", ParamType::kDouble).positive()}),
      ParamSpec("friction", ParamType::kDouble, "mu of the QP's friction polyhedron (the plan's)").positive(),
      ParamSpec("simulator", ParamType::kMap, "the simulated world and its integrator (src/sim)")
          .withFields({ParamSpec("friction", ParamType::kDouble, "mu of the simulated contacts").positive(),
                       ParamSpec("rtol", ParamType::kDouble, "IDA relative = absolute tolerance").positive(),
                       ParamSpec("max_steps", ParamType::kInt,
                                 "IDA internal steps per run (the CPU budget: beyond it the run fails, reported)")
                           .positive()}),
      ParamSpec("track_foothold_offset", ParamType::kBool, "track the plan moved to where the feet landed (control/README.md)"),
      ParamSpec("tracked_coordinates", ParamType::kStrings, "coordinates of the error metrics and the figure")
          .nonEmpty()
          .distinct(),
      ParamSpec("impact_window", ParamType::kDouble, "s, the window before / after a planned impact of its errors")
          .positive(),
      ParamSpec("periodicity_tolerance", ParamType::kDouble, "max |x(start) - M x(end)| of the plan (forward position left out)")
          .positive(),
      ParamSpec("fall", ParamType::kMap, "fall detector (sim/fall_detector.h)")
          .withFields({ParamSpec("pelvis_body", ParamType::kString),
                       ParamSpec("min_pelvis_height", ParamType::kDouble, "m above the terrain").nonNegative(),
                       ParamSpec("max_torso_angle", ParamType::kDouble, "rad from world z").positive(),
                       ParamSpec("foot_bodies", ParamType::kStrings).nonEmpty()}),
      ParamSpec("basin", ParamType::kMap, "sweep of seeded random start perturbations in the tangent plane")
          .optional()
          .withFields({ParamSpec("sizes", ParamType::kDoubles, "perturbation norms, increasing").positive().nonEmpty(),
                       ParamSpec("trials", ParamType::kInt, "per size").positive(),
                       ParamSpec("success_fraction", ParamType::kDouble, "tracked fraction that counts").positive(),
                       ParamSpec("controller", ParamType::kString).oneOf({"qp", "tvlqr", "open_loop"})}),
  };
}

/// The shortest knot interval of the plan and its mode.
std::pair<double, std::string> shortestKnotInterval(const trajectory::Trajectory& plan) {
  double h = INFINITY;
  std::string mode;
  for (const trajectory::Mode& m : plan.modes())
    for (Eigen::Index k = 0; k + 1 < m.knot_times.size(); ++k)
      if (m.knot_times(k + 1) - m.knot_times(k) < h) {
        h = m.knot_times(k + 1) - m.knot_times(k);
        mode = m.name;
      }
  return {h, mode};
}

void parsePlan(const Config& cfg, TrackingProblem& p) {
  const std::string file = cfg.getString("plan");
  p.plan_file = std::filesystem::path(cfg.file()).parent_path() / file;
  try {
    p.plan = std::make_shared<trajectory::Trajectory>(trajectory::loadTrajectory(p.plan_file, p.model_file));
    p.terrain = planTerrain(p.plan_file, nullptr, cfg.robotSearchPath().dirs).terrain;
  } catch (const std::exception& e) {
    cfg.invalid("plan", "", std::string("robot '") + p.robot + "': " + e.what());
  }
}

/// The control period must leave at least two samples in every knot
/// interval of the plan (its inputs change at the knots; the shortest
/// double-support interval of the walk is 0.02 s).
void checkControlRate(const Config& cfg, const TrackingProblem& p, double rate) {
  const auto [h, mode] = shortestKnotInterval(*p.plan);
  if (2.0 / rate > h)
    cfg.invalid("control_rate", "",
                num(rate) + " Hz leaves fewer than 2 samples in the plan's shortest knot interval, " + num(h) +
                    " s in mode '" + mode + "' (need >= " + num(2.0 / h) + " Hz)");
}

std::vector<int> coordinates(const Config& cfg, const multibody::Model& model, const std::string& key,
                             std::vector<std::string>* names) {
  const std::vector<std::string> all = model.coordinateNames();
  std::vector<int> idx;
  const std::vector<std::string> v = cfg.getStrings(key);
  for (size_t i = 0; i < v.size(); ++i) {
    const auto it = std::find(all.begin(), all.end(), v[i]);
    if (it == all.end()) cfg.invalid(key, "[" + std::to_string(i) + "]", "robot '" + model.name + "' has no coordinate '" + v[i] + "'");
    idx.push_back(static_cast<int>(it - all.begin()));
  }
  *names = v;
  return idx;
}

sim::FallCriteria parseFall(const Config& cfg, const multibody::Model& model) {
  const Config f = cfg.child("fall");
  sim::FallCriteria c;
  c.pelvis_body = f.getString("pelvis_body");
  c.min_pelvis_height = f.getDouble("min_pelvis_height");
  c.max_torso_angle = f.getDouble("max_torso_angle");
  c.foot_bodies = f.getStrings("foot_bodies");
  try {
    sim::FallDetector check(model, c);
  } catch (const ArgumentError& e) {
    cfg.invalid("fall", "", e.what());
  }
  return c;
}

BasinSweep parseBasin(const Config& cfg) {
  const Config b = cfg.child("basin");
  BasinSweep s;
  s.sizes = b.getDoubles("sizes", Sign::kPositive);
  for (size_t i = 1; i < s.sizes.size(); ++i)
    if (!(s.sizes[i] > s.sizes[i - 1])) b.invalid("sizes", "[" + std::to_string(i) + "]", "sizes must increase");
  s.trials = b.getInt("trials", Sign::kPositive);
  s.success_fraction = b.getDouble("success_fraction", Sign::kPositive);
  if (s.success_fraction > 1.0) b.invalid("success_fraction", "", "must be in (0, 1]");
  s.controller = controllerKindFromString(b.getString("controller"), b.keyPath("controller"));
  return s;
}

}  // namespace

const Schema& trackingSchema() {
  static const Schema s = makeSchema();
  return s;
}

TrackingProblem parseTrackingProblem(const Config& cfg) {
  TrackingProblem p;
  p.robot = cfg.getRobot("robot");
  p.model_file = cfg.robotModelFile(p.robot);
  p.model = std::make_shared<multibody::Model>(multibody::loadModel(p.model_file));
  const multibody::Model& model = *p.model;
  parsePlan(cfg, p);
  p.forward_coordinate = cfg.getString("forward_coordinate");
  const std::vector<std::string> names = model.coordinateNames();
  if (std::find(names.begin(), names.end(), p.forward_coordinate) == names.end())
    cfg.invalid("forward_coordinate", "", "robot '" + model.name + "' has no coordinate '" + p.forward_coordinate + "'");
  p.steps = cfg.getInt("steps", Sign::kPositive);
  for (const std::string& c : cfg.getStrings("controllers"))
    p.controllers.push_back(controllerKindFromString(c, cfg.keyPath("controllers")));
  const double rate = cfg.getDouble("control_rate", Sign::kPositive);
  checkControlRate(cfg, p, rate);
  const Config w = cfg.child("lqr");
  p.weights = lqr::LqrWeights::uniform(model.nq(), model.nu(), w.getDouble("position_weight", Sign::kPositive),
                                       w.getDouble("velocity_weight", Sign::kPositive),
                                       w.getDouble("input_weight", Sign::kPositive));
  p.setup.qp.control_rate = p.setup.sim.control_rate = rate;
  p.setup.qp.mu = cfg.getDouble("friction", Sign::kPositive);
  const Config sim = cfg.child("simulator");
  p.setup.sim.contact.mu = sim.getDouble("friction", Sign::kPositive);
  p.setup.sim.ida.rtol = p.setup.sim.ida.atol = sim.getDouble("rtol", Sign::kPositive);
  p.setup.sim.ida.max_steps = sim.getInt("max_steps", Sign::kPositive);
  p.setup.qp.terrain = p.terrain;
  p.setup.qp.track_foothold_offset = cfg.getBool("track_foothold_offset");
  p.setup.sim.contact.terrain = p.terrain;
  p.setup.sim.fall = parseFall(cfg, model);
  p.tracked = coordinates(cfg, model, "tracked_coordinates", &p.tracked_names);
  p.impact_window = cfg.getDouble("impact_window", Sign::kPositive);
  p.periodicity_tolerance = cfg.getDouble("periodicity_tolerance", Sign::kPositive);
  try {
    MirroredGait check(model, *p.plan, p.steps, p.forward_coordinate, p.periodicity_tolerance);
  } catch (const ArgumentError& e) {
    cfg.invalid("plan", "", e.what());
  }
  if (cfg.has("basin")) p.basin = parseBasin(cfg);
  return p;
}

}  // namespace dircon::experiment
