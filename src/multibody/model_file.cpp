// Reads a model file (YAML, see robots/README.md) into ModelOptions and
// builds the Model from the URDF it names. Every rejection names the file and
// the key path; no yaml-cpp exception escapes unwrapped.
#include <cmath>
#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include "common/error.h"
#include "common/text_file.h"
#include "common/yaml_budget.h"
#include "multibody/model.h"

namespace dircon::multibody {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

/// `where` + `key` as a key path ("contacts[0]" + "point" -> "contacts[0].point").
std::string path(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

/// Every mapping in the document has distinct, plain-string keys (yaml-cpp
/// keeps duplicates and `node[key]` silently returns the first).
void checkTree(const YAML::Node& node, const std::string& file, const std::string& where) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar())
        fail(file, (where.empty() ? "top level" : where) + ": keys must be plain strings");
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) fail(file, path(where, key) + ": duplicate key");
      checkTree(kv.second, file, path(where, key));
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) checkTree(node[i], file, where + "[" + std::to_string(i) + "]");
  }
}

void checkKeys(const YAML::Node& node, const std::set<std::string>& allowed, const std::string& file,
               const std::string& where) {
  if (!node.IsMap()) fail(file, (where.empty() ? "the model file" : where) + ": expected a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(file, (where.empty() ? "" : where + ": ") + "unknown key '" + key + "' (allowed: " + list + ")");
    }
  }
}

/// node[key], which must be a mapping (`springs: 5` is an error, not "none").
YAML::Node mapAt(const YAML::Node& node, const std::string& key, const std::string& file, const std::string& where) {
  const YAML::Node n = node[key];
  if (!n.IsMap()) fail(file, path(where, key) + ": expected a mapping");
  return n;
}

/// node[key], which must be a list (`contacts: 5` is an error, not "none").
YAML::Node listAt(const YAML::Node& node, const std::string& key, const std::string& file, const std::string& where) {
  const YAML::Node n = node[key];
  if (!n.IsSequence()) fail(file, path(where, key) + ": expected a list");
  return n;
}

template <class T>
T get(const YAML::Node& node, const std::string& key, const std::string& file, const std::string& where) {
  try {
    return node[key].as<T>();
  } catch (const YAML::Exception&) {
    fail(file, path(where, key) + ": has the wrong type");
  }
}

std::string getString(const YAML::Node& node, const std::string& key, const std::string& file,
                      const std::string& where) {
  if (!node[key].IsScalar()) fail(file, path(where, key) + ": expected a string");
  return node[key].Scalar();
}

double getFinite(const YAML::Node& node, const std::string& key, const std::string& file,
                 const std::string& where) {
  const double v = get<double>(node, key, file, where);
  if (!std::isfinite(v)) fail(file, path(where, key) + ": must be a finite number");
  return v;
}

Eigen::Vector3d getVec3(const YAML::Node& node, const std::string& key, const std::string& file,
                        const std::string& where) {
  const auto v = get<std::vector<double>>(node, key, file, where);
  if (v.size() != 3) fail(file, path(where, key) + ": expected 3 numbers");
  Eigen::Vector3d r(v[0], v[1], v[2]);
  if (!r.allFinite()) fail(file, path(where, key) + ": must be finite");
  return r;
}

/// Fails unless `node` has `key`.
void require(const YAML::Node& node, const std::string& key, const std::string& file, const std::string& where) {
  if (!node[key]) fail(file, where + ": missing key '" + key + "'");
}

ModelOptions::PointSpec pointSpec(const YAML::Node& n, const std::string& link_key, const std::string& point_key,
                                  const std::string& file, const std::string& where) {
  require(n, link_key, file, where);
  require(n, point_key, file, where);  // no silent default at the link origin
  ModelOptions::PointSpec s;
  s.link = getString(n, link_key, file, where);
  s.p_LC = getVec3(n, point_key, file, where);
  return s;
}

ModelOptions::LoopSpec loopSpec(const YAML::Node& c, const std::string& file, const std::string& where) {
  checkKeys(c, {"name", "kind", "link", "point", "link_b", "point_b", "anchor", "length"}, file, where);
  require(c, "name", file, where);
  require(c, "kind", file, where);
  ModelOptions::LoopSpec l;
  l.name = getString(c, "name", file, where);
  const std::string kind = getString(c, "kind", file, where);
  std::set<std::string> needs;  // keys this kind uses besides name, kind, link, point
  if (kind == "point_to_world") {
    l.kind = LoopConstraint::Kind::kPointToWorld;
    needs = {"anchor"};
  } else if (kind == "point_to_point") {
    l.kind = LoopConstraint::Kind::kPointToPoint;
    needs = {"link_b", "point_b"};
  } else if (kind == "distance") {
    l.kind = LoopConstraint::Kind::kDistance;
    needs = {"anchor", "length"};
  } else {
    fail(file, where + ".kind: '" + kind + "' is not point_to_world, point_to_point or distance");
  }
  for (const std::string key : {"link_b", "point_b", "anchor", "length"}) {
    if (needs.count(key)) require(c, key, file, where);
    else if (c[key]) fail(file, path(where, key) + ": does not apply to kind " + kind);
  }
  l.a = pointSpec(c, "link", "point", file, where);
  l.a.name = l.name;
  if (l.kind == LoopConstraint::Kind::kPointToPoint) l.b = pointSpec(c, "link_b", "point_b", file, where);
  if (c["anchor"]) l.anchor_W = getVec3(c, "anchor", file, where);
  if (c["length"]) l.length = getFinite(c, "length", file, where);
  return l;
}

ModelOptions readOptions(const YAML::Node& root, const std::string& file) {
  ModelOptions opt;
  const std::string fb = root["floating_base"] ? getString(root, "floating_base", file, "") : "none";
  if (fb == "none") opt.floating_base = FloatingBase::kNone;
  else if (fb == "planar") opt.floating_base = FloatingBase::kPlanar;
  else if (fb == "spatial" || fb == "3d") opt.floating_base = FloatingBase::kSpatial;
  else fail(file, "floating_base: '" + fb + "' is not one of none, planar, spatial");
  if (root["planar"]) {
    opt.planar = get<bool>(root, "planar", file, "");
    if (!opt.planar && opt.floating_base == FloatingBase::kPlanar)
      fail(file, "planar: false contradicts floating_base: planar (a planar base is planar; drop the key)");
  }
  if (root["ignore_joint_friction"]) opt.ignore_joint_friction = get<bool>(root, "ignore_joint_friction", file, "");
  if (root["inertia_repair"]) {
    const std::string mode = getString(root, "inertia_repair", file, "");
    if (mode == "balance") opt.inertia_repair = ModelOptions::InertiaRepairMode::kBalance;
    else if (mode != "none") fail(file, "inertia_repair: '" + mode + "' is not one of none, balance");
  }
  if (root["gravity"]) opt.gravity_W = getVec3(root, "gravity", file, "");
  if (root["actuated"]) {
    const YAML::Node list = listAt(root, "actuated", file, "");
    for (size_t i = 0; i < list.size(); ++i) {
      if (!list[i].IsScalar()) fail(file, "actuated[" + std::to_string(i) + "]: expected a joint name");
      opt.actuated.push_back(list[i].Scalar());
    }
  }
  if (root["torque_limits"]) {
    const YAML::Node map = mapAt(root, "torque_limits", file, "");
    for (const auto& kv : map) opt.torque_limits[kv.first.Scalar()] = getFinite(map, kv.first.Scalar(), file, "torque_limits");
  }
  if (root["springs"]) {
    const YAML::Node map = mapAt(root, "springs", file, "");
    for (const auto& kv : map) {
      const std::string j = kv.first.Scalar();
      const std::string where = "springs." + j;
      checkKeys(kv.second, {"stiffness", "damping", "rest"}, file, where);
      ModelOptions::Spring s;
      if (kv.second["stiffness"]) s.stiffness = getFinite(kv.second, "stiffness", file, where);
      if (kv.second["damping"]) s.damping = getFinite(kv.second, "damping", file, where);
      if (kv.second["rest"]) s.rest = getFinite(kv.second, "rest", file, where);
      opt.springs[j] = s;
    }
  }
  if (root["contacts"]) {
    const YAML::Node list = listAt(root, "contacts", file, "");
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node c = list[i];
      const std::string where = "contacts[" + std::to_string(i) + "]";
      checkKeys(c, {"name", "link", "point"}, file, where);
      require(c, "name", file, where);
      auto s = pointSpec(c, "link", "point", file, where);
      s.name = getString(c, "name", file, where);
      opt.contacts.push_back(s);
    }
  }
  if (root["loops"]) {
    const YAML::Node list = listAt(root, "loops", file, "");
    for (size_t i = 0; i < list.size(); ++i)
      opt.loops.push_back(loopSpec(list[i], file, "loops[" + std::to_string(i) + "]"));
  }
  if (root["mirror"]) {
    const YAML::Node m = root["mirror"];
    checkKeys(m, {"swap", "flip"}, file, "mirror");
    ModelOptions::MirrorSpec spec;
    if (m["swap"]) {
      const YAML::Node list = listAt(m, "swap", file, "mirror");
      for (size_t i = 0; i < list.size(); ++i) {
        const YAML::Node e = list[i];
        const std::string key = "mirror.swap[" + std::to_string(i) + "]";
        if (!e.IsSequence() || e.size() != 2 || !e[0].IsScalar() || !e[1].IsScalar())
          fail(file, key + ": expected a pair of joint names [left, right]" +
                         (e.IsSequence() ? ", got " + std::to_string(e.size()) + " entries" : std::string()));
        spec.swap.emplace_back(e[0].Scalar(), e[1].Scalar());
      }
    }
    if (m["flip"]) {
      const YAML::Node list = listAt(m, "flip", file, "mirror");
      for (size_t i = 0; i < list.size(); ++i) {
        if (!list[i].IsScalar()) fail(file, "mirror.flip[" + std::to_string(i) + "]: expected a joint name");
        spec.flip.push_back(list[i].Scalar());
      }
    }
    opt.mirror = spec;
  }
  if (root["home"]) {
    const YAML::Node map = mapAt(root, "home", file, "");
    for (const auto& kv : map) opt.home[kv.first.Scalar()] = getFinite(map, kv.first.Scalar(), file, "home");
  }
  return opt;
}

}  // namespace

Model loadModel(const std::string& model_file) {
  namespace fs = std::filesystem;
  const std::string text = readTextFile(model_file, "the model file");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(model_file, std::string("malformed YAML: ") + e.what());
  }
  ModelOptions opt;
  std::string urdf_name;
  try {
    checkYamlBudget(root, model_file);  // before any walk over it (an alias bomb)
    checkTree(root, model_file, "");
    checkKeys(root,
              {"name", "urdf", "floating_base", "planar", "gravity", "actuated", "torque_limits", "springs",
               "contacts", "loops", "home", "mirror", "description", "ignore_joint_friction",
               "inertia_repair"},
              model_file, "");
    require(root, "urdf", model_file, "the model file");
    if (root["name"]) getString(root, "name", model_file, "");
    if (root["description"]) getString(root, "description", model_file, "");
    urdf_name = getString(root, "urdf", model_file, "");
    opt = readOptions(root, model_file);
  } catch (const YAML::Exception& e) {  // a case the checks above missed: still name the file and line
    fail(model_file, std::string("unexpected YAML structure: ") + e.what());
  }
  const fs::path urdf_path = fs::path(model_file).parent_path() / urdf_name;
  std::string urdf_text;
  try {
    urdf_text = readTextFile(urdf_path, "the URDF");
  } catch (const InputError& e) {
    fail(model_file, std::string("urdf: ") + e.what());
  }
  Model m;
  try {
    m = buildModel(urdf_text, opt, urdf_path.string());
  } catch (const InputError& e) {  // keys such as home/springs come from the model file: name it too
    fail(model_file, e.what());
  }
  if (root["name"]) m.name = root["name"].Scalar();
  m.source = model_file;
  return m;
}

}  // namespace dircon::multibody
