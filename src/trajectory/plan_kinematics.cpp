#include "trajectory/plan_kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "common/error.h"
#include "multibody/constraints.h"
#include "multibody/kinematics.h"
#include "trajectory/trajectory_file.h"

namespace dircon::trajectory {
namespace {

namespace mb = multibody;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTerrainMargin = 0.5;  ///< m around the drawn points

json vectorJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
json point3Json(const Eigen::Vector3d& p) { return {p(0), p(1), p(2)}; }

/// The contacts of one body in order around their centroid, in the plane of
/// their two widest body-frame coordinates.
std::vector<int> contactOutline(const mb::Model& model, int body) {
  std::vector<int> ids;
  for (size_t k = 0; k < model.contacts.size(); ++k)
    if (model.contacts[k].body == body) ids.push_back(static_cast<int>(k));
  if (ids.size() < 3) return ids;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo, mean = Eigen::Vector3d::Zero();
  for (int k : ids) {
    lo = lo.cwiseMin(model.contacts[k].p_BC);
    hi = hi.cwiseMax(model.contacts[k].p_BC);
    mean += model.contacts[k].p_BC / static_cast<double>(ids.size());
  }
  std::vector<int> axes{0, 1, 2};
  const Eigen::Vector3d spread = hi - lo;
  std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return spread(a) > spread(b); });
  const auto angle = [&](int k) {
    const Eigen::Vector3d d = model.contacts[k].p_BC - mean;
    return std::atan2(d(axes[1]), d(axes[0]));
  };
  std::stable_sort(ids.begin(), ids.end(), [&](int a, int b) { return angle(a) < angle(b); });
  return ids;
}

int addPoint(StickFigure& f, const std::string& name, DrawnPoint::Kind kind, int body, const Eigen::Vector3d& p_BC) {
  f.points.push_back({name, kind, mb::PointOnBody{name, body, p_BC}});
  return static_cast<int>(f.points.size()) - 1;
}

/// The contact points, each joined to its body's origin, and each body's
/// contacts joined around their outline.
void addContacts(const mb::Model& model, const std::vector<int>& body_point, StickFigure& f) {
  for (const auto& c : model.contacts) {
    const int i = addPoint(f, c.name, DrawnPoint::Kind::kContact, c.body, c.p_BC);
    f.contact_points.push_back(i);
    if (body_point[c.body] >= 0) f.segments.push_back({model.bodies[c.body].name, body_point[c.body], i});
  }
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const std::vector<int> ids = contactOutline(model, static_cast<int>(b));
    const size_t n = ids.size(), edges = n > 2 ? n : n - (n > 0);
    for (size_t e = 0; e < edges; ++e)
      f.segments.push_back({model.bodies[b].name, f.contact_points[ids[e]], f.contact_points[ids[(e + 1) % n]]});
  }
}

/// "file: what", or `what` without a file name.
std::string inFile(const std::string& file, const std::string& what) {
  return file.empty() ? what : file + ": " + what;
}

}  // namespace

std::string toString(DrawnPoint::Kind kind) {
  switch (kind) {
    case DrawnPoint::Kind::kBody: return "body";
    case DrawnPoint::Kind::kFrame: return "frame";
    case DrawnPoint::Kind::kContact: return "contact";
    case DrawnPoint::Kind::kComTip: return "com_tip";
  }
  return "?";
}

int baseCoordinates(const mb::Model& model) {
  switch (model.floating_base) {
    case mb::FloatingBase::kNone: return 0;
    case mb::FloatingBase::kPlanar: return 3;
    case mb::FloatingBase::kSpatial: return 6;
  }
  return 0;
}

StickFigure stickFigure(const mb::Model& model) {
  StickFigure f;
  const int nb = static_cast<int>(model.bodies.size());
  const int first = baseCoordinates(model);  // the root link's body (the world for a fixed base)
  std::vector<int> body_point(nb, -1);
  std::vector<bool> drawn_from(nb, false);
  for (int b = first; b < nb; ++b) {
    body_point[b] = addPoint(f, model.bodies[b].name, DrawnPoint::Kind::kBody, b, Eigen::Vector3d::Zero());
    const int p = model.bodies[b].parent;
    if (b > 0 && p >= 0 && body_point[p] >= 0) {
      f.segments.push_back({model.bodies[p].name, body_point[p], body_point[b]});
      drawn_from[p] = true;
    }
  }
  for (const auto& [link, F] : model.frames) {
    if (body_point[F.body] < 0 || link == model.bodies[F.body].name || F.p_BF.norm() < 1e-12) continue;
    f.segments.push_back({model.bodies[F.body].name, body_point[F.body],
                          addPoint(f, link, DrawnPoint::Kind::kFrame, F.body, F.p_BF)});
    drawn_from[F.body] = true;
  }
  for (const auto& c : model.contacts) drawn_from[c.body] = true;
  addContacts(model, body_point, f);
  for (int b = std::max(first, 1); b < nb; ++b) {
    const mb::Body& B = model.bodies[b];
    if (drawn_from[b] || B.com_B.norm() < 1e-9) continue;
    f.segments.push_back({B.name, body_point[b], addPoint(f, B.name + ":com_tip", DrawnPoint::Kind::kComTip, b,
                                                          2.0 * B.com_B)});
  }
  return f;
}

std::vector<double> modeSampleTimes(const Mode& mode, int per_mode) {
  const double t0 = mode.startTime(), t1 = mode.endTime(), tol = 1e-9 * (t1 - t0);
  const Eigen::VectorXd& breaks = mode.state.times();
  std::vector<double> ts(breaks.data(), breaks.data() + breaks.size());
  for (int i = 1; i + 1 < per_mode; ++i) {  // the ends are breakpoints
    const double t = t0 + (t1 - t0) * i / (per_mode - 1);
    if ((breaks.array() - t).abs().minCoeff() > tol) ts.push_back(t);
  }
  std::sort(ts.begin(), ts.end());
  return ts;
}

Eigen::Matrix3Xd contactForces_W(const mb::Model& model, const Mode& mode, const Eigen::VectorXd& lambda) {
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Constant(3, static_cast<Eigen::Index>(model.contacts.size()), kNaN);
  const mb::ConstraintSet set = mb::makeConstraintSet(model, mode.contacts);
  for (size_t k = 0; k < set.contacts.size(); ++k) {
    const int row = mb::contactRowOffset(model, set, static_cast<int>(k));
    f.col(set.contacts[k]).setZero();
    for (size_t a = 0; a < model.constraint_axes.size(); ++a)
      f(model.constraint_axes[a], set.contacts[k]) = lambda(row + static_cast<Eigen::Index>(a));
  }
  return f;
}

TerrainGeometry terrainGeometry(const mb::Terrain& terrain, double x_lo, double x_hi, double y_lo, double y_hi) {
  TerrainGeometry g;
  const double z0 = terrain.z0;
  if (terrain.kind == mb::Terrain::Kind::kFlat) {
    g.surfaces.push_back({z0, x_lo, x_hi, y_lo, y_hi});
    g.profile_xz = {{x_lo, z0}, {x_hi, z0}};
    return g;
  }
  const double xs = std::clamp(terrain.step_x, x_lo, x_hi), z1 = z0 + terrain.step_height;
  g.surfaces.push_back({z0, x_lo, xs, y_lo, y_hi});
  g.surfaces.push_back({z1, xs, x_hi, y_lo, y_hi});
  if (terrain.step_height > 0)  // the step up: a box on the far side of the riser
    g.boxes.push_back({{xs, y_lo, z0}, {x_hi, y_hi, z1}});
  else if (terrain.step_height < 0)  // a step down: the near side's level above the far one
    g.boxes.push_back({{x_lo, y_lo, z1}, {xs, y_hi, z0}});
  g.profile_xz = {{x_lo, z0}, {xs, z0}, {xs, z1}, {x_hi, z1}};
  return g;
}

namespace {

/// The samples block; also widens [lo, hi], the horizontal extent of the drawn points.
json samplesJson(const mb::Model& model, const Trajectory& plan, const StickFigure& f, int per_mode,
                 Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  json t = json::array(), mode = json::array(), knot = json::array(), q = json::array(), u = json::array(),
       com = json::array(), points = json::array(), forces = json::array();
  mb::Data<double> data(model);
  for (int j = 0; j < plan.numModes(); ++j) {
    const Mode& M = plan.mode(j);
    const Eigen::VectorXd& knots = M.knot_times;
    for (double tk : modeSampleTimes(M, per_mode)) {
      const Eigen::VectorXd x = M.state.value(tk);
      mb::forwardKinematics(model, data, x.head(model.nq()));
      json p = json::array();
      for (const DrawnPoint& d : f.points) {
        const Eigen::Vector3d p_W = mb::pointPosition(data, d.point);
        lo = lo.cwiseMin(p_W);
        hi = hi.cwiseMax(p_W);
        p.push_back(point3Json(p_W));
      }
      const Eigen::Matrix3Xd f_W = contactForces_W(model, M, M.force.value(tk));
      json fc = json::array();
      for (Eigen::Index k = 0; k < f_W.cols(); ++k) fc.push_back(std::isnan(f_W(0, k)) ? json() : point3Json(f_W.col(k)));
      t.push_back(tk);
      mode.push_back(j);
      knot.push_back(std::find(knots.data(), knots.data() + knots.size(), tk) != knots.data() + knots.size());
      q.push_back(vectorJson(x.head(model.nq())));
      u.push_back(vectorJson(M.input.value(tk)));
      com.push_back(point3Json(mb::centerOfMass(model, data)));
      points.push_back(std::move(p));
      forces.push_back(std::move(fc));
    }
  }
  return {{"t", t}, {"mode", mode}, {"knot", knot}, {"q", q}, {"u", u}, {"com_W", com}, {"p_W", points},
          {"contact_force_W", forces}};
}

json modesJson(const mb::Model& model, const Trajectory& plan) {
  json modes = json::array();
  for (const Mode& M : plan.modes()) {
    json impulse = json::object();
    if (M.impulse.size()) {
      const Eigen::Matrix3Xd L_W = contactForces_W(model, M, M.impulse);
      for (const auto& c : M.contacts) impulse[c] = point3Json(L_W.col(model.contactIndex(c)));
    }
    modes.push_back({{"name", M.name}, {"contacts", M.contacts}, {"start_time", M.startTime()},
                     {"end_time", M.endTime()}, {"knot_times", vectorJson(M.knot_times)}, {"impulse_W", impulse}});
  }
  return modes;
}

json figureJson(const StickFigure& f, const mb::Model& model) {
  json points = json::array(), segments = json::array(), contacts = json::array();
  for (const DrawnPoint& d : f.points)
    points.push_back({{"name", d.name}, {"kind", toString(d.kind)}, {"link", model.bodies[d.point.body].name}});
  for (const auto& s : f.segments) segments.push_back({{"link", s.link}, {"from", s.from}, {"to", s.to}});
  for (size_t k = 0; k < model.contacts.size(); ++k)
    contacts.push_back({{"name", model.contacts[k].name}, {"point", f.contact_points[k]}});
  return {{"points", points}, {"segments", segments}, {"contacts", contacts}};
}

json terrainJson(const KinematicsRequest& r, Eigen::Vector3d lo, Eigen::Vector3d hi) {
  lo.array() -= kTerrainMargin;
  hi.array() += kTerrainMargin;
  if (r.terrain.kind == mb::Terrain::Kind::kStep) {
    lo(0) = std::min(lo(0), r.terrain.step_x - kTerrainMargin);
    hi(0) = std::max(hi(0), r.terrain.step_x + kTerrainMargin);
  }
  const TerrainGeometry g = terrainGeometry(r.terrain, lo(0), hi(0), lo(1), hi(1));
  json surfaces = json::array(), boxes = json::array(), profile = json::array();
  for (const auto& s : g.surfaces) surfaces.push_back({{"z", s.z}, {"x", {s.x_lo, s.x_hi}}, {"y", {s.y_lo, s.y_hi}}});
  for (const auto& b : g.boxes) boxes.push_back({{"min", point3Json(b.min)}, {"max", point3Json(b.max)}});
  for (const auto& p : g.profile_xz) profile.push_back({p(0), p(1)});
  json t = terrainToJson(r.terrain);
  t["source"] = r.terrain_source;
  t["describe"] = r.terrain.describe();
  t["surfaces"] = surfaces;
  t["boxes"] = boxes;
  t["profile_xz"] = profile;
  return t;
}

void checkBudget(const Trajectory& plan, const KinematicsRequest& r) {
  const std::string arg = "--samples " + std::to_string(r.samples_per_mode);
  if (r.samples_per_mode < 2 || r.samples_per_mode > kMaxKinematicsSamplesPerMode)
    throw ArgumentError(inFile(r.trajectory_file, arg + ": expected samples per mode in [2, " +
                                                         std::to_string(kMaxKinematicsSamplesPerMode) + "]"));
  long total = 0;
  for (const Mode& M : plan.modes()) total += r.samples_per_mode + M.state.times().size();
  if (total > kMaxKinematicsSamples)
    throw ArgumentError(inFile(r.trajectory_file, arg + ": " + std::to_string(plan.numModes()) +
                                                         " modes would give up to " + std::to_string(total) +
                                                         " samples, more than the budget of " +
                                                         std::to_string(kMaxKinematicsSamples)));
}

}  // namespace

json planKinematics(const mb::Model& model, const Trajectory& plan, const KinematicsRequest& r) {
  checkBudget(plan, r);
  plan.checkModel("planKinematics", model);
  const StickFigure f = stickFigure(model);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  json samples = samplesJson(model, plan, f, r.samples_per_mode, lo, hi);
  json doc = {{"format", "dircon_plan_kinematics"},
              {"version", 1},
              {"robot",
               {{"name", model.name}, {"model_sha256", r.model_sha256}, {"nq", model.nq()}, {"nu", model.nu()},
                {"planar", model.planar()}}},
              {"trajectory", r.trajectory_file},
              {"coordinates", model.coordinateNames()},
              {"base_coordinates", baseCoordinates(model)},
              {"actuated", model.actuated},
              {"figure", figureJson(f, model)},
              {"modes", modesJson(model, plan)},
              {"samples", std::move(samples)}};
  doc["terrain"] = terrainJson(r, lo, hi);
  return doc;
}

}  // namespace dircon::trajectory
