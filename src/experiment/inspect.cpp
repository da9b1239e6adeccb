#include "experiment/inspect.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "common/error.h"
#include "common/text_file.h"
#include "multibody/model.h"

namespace dircon::experiment {
namespace {
namespace fs = std::filesystem;
using multibody::Model;

Model loadUrdf(const fs::path& file) {
  return multibody::buildModel(readTextFile(file, "the URDF"), {}, file.string());
}

Model load(const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec)) return multibody::loadModel((p / "model.yaml").string());
  if (p.extension() == ".urdf") return loadUrdf(p);
  if (!fs::exists(p, ec)) throw InputError(path + ": no such file (dircon inspect <model.yaml | robot.urdf | dir>)");
  return multibody::loadModel(path);
}

std::string number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << std::setprecision(6) << x;
  return os.str();
}

std::string vec3(const Eigen::Vector3d& v) {
  return "(" + number(v(0)) + ", " + number(v(1)) + ", " + number(v(2)) + ")";
}

const char* baseName(multibody::FloatingBase b) {
  switch (b) {
    case multibody::FloatingBase::kNone: return "fixed";
    case multibody::FloatingBase::kPlanar: return "planar floating (x, z, pitch)";
    case multibody::FloatingBase::kSpatial: return "spatial floating (x, y, z, roll, pitch, yaw)";
  }
  return "?";
}

void printCoordinates(const Model& m, std::ostream& out) {
  out << "coordinates (" << m.nq() << "): index name type [q_lower, q_upper] |v| max, effort, actuated (|u| max)\n";
  for (int i = 0; i < m.nq(); ++i) {
    const auto& b = m.bodies[i + 1];
    out << "  " << std::setw(3) << i << " " << b.joint_name << " "
        << (b.joint_type == multibody::JointType::kRevolute ? "revolute" : "prismatic") << " ["
        << number(m.q_lower(i)) << ", " << number(m.q_upper(i)) << "] velocity " << number(m.velocity_limit(i))
        << ", effort " << (m.effort_limit(i) > 0 ? number(m.effort_limit(i)) : std::string("none"));
    int k = -1;
    for (int c = 0; c < m.nu(); ++c)
      if (m.B(i, c) != 0.0) k = c;
    out << (k < 0 ? ", passive" : ", actuated u" + std::to_string(k) + " (" + number(m.torque_limit(k)) + ")");
    for (const auto& L : m.loops)
      if (L.kind == multibody::LoopConstraint::Kind::kJointCoupling && L.coordinate == i)
        out << ", mimics " << m.bodies[L.leader + 1].joint_name << " (x " << number(L.multiplier) << " + "
            << number(L.offset) << ")";
    out << "\n";
  }
}

void printBodies(const Model& m, std::ostream& out) {
  out << "bodies (" << m.bodies.size() << ", the world first): name, parent, mass\n";
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const auto& body = m.bodies[b];
    out << "  " << std::setw(3) << b << " " << body.name << ", parent "
        << (body.parent < 0 ? std::string("-") : m.bodies[body.parent].name) << ", " << number(body.mass) << " kg"
        << (b == 0 && body.mass > 0 ? " (links welded to the world)" : "") << "\n";
  }
  out << "total mass: " << number(m.totalMass()) << " kg\n";
}

void printConstraints(const Model& m, std::ostream& out) {
  out << "contacts (" << m.contacts.size() << "):\n";
  for (const auto& c : m.contacts)
    out << "  " << c.name << " on " << m.bodies[c.body].name << " at " << vec3(c.p_BC) << " (body frame)\n";
  out << "loops (" << m.loops.size() << ", always active):\n";
  for (const auto& L : m.loops) {
    out << "  " << L.name << ": ";
    switch (L.kind) {
      case multibody::LoopConstraint::Kind::kPointToWorld: out << "point to world"; break;
      case multibody::LoopConstraint::Kind::kPointToPoint: out << "point to point"; break;
      case multibody::LoopConstraint::Kind::kDistance: out << "distance " << number(L.length); break;
      case multibody::LoopConstraint::Kind::kJointCoupling: out << "joint coupling (URDF <mimic>)"; break;
    }
    out << "\n";
  }
}

}  // namespace

void inspectModel(const std::string& path, std::ostream& out) {
  const Model m = load(path);
  out << "model: " << m.name << " (" << m.source << ")\n"
      << "base: " << baseName(m.floating_base) << (m.planar() ? ", planar (x-z)" : "") << "\n"
      << "DOF: nq = " << m.nq() << ", nv = " << m.nv() << ", nu = " << m.nu() << "\n"
      << "gravity: " << vec3(m.gravity_W) << "\n";
  printCoordinates(m, out);
  printBodies(m, out);
  printConstraints(m, out);
  out << "inertia_repair: " << m.inertia_repair << " (" << m.inertia_repairs.size() << " links changed)\n";
  out << "warnings (" << m.warnings.size() << "):\n";
  for (const auto& w : m.warnings) out << "  " << w << "\n";
}

}  // namespace dircon::experiment
