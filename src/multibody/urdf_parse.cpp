#include "multibody/urdf_parse.h"

#include <mutex>
#include <set>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "common/error.h"

namespace dircon::multibody::detail {
namespace {

/// urdfdom reports why it rejects or skips an element through console_bridge
/// (to stderr by default). This handler collects those messages while one
/// URDF is parsed, so that the reason reaches the exception text (and a run's
/// log), not only the terminal. console_bridge's handler is process-global:
/// parses are serialised by a mutex (parseUrdf).
class UrdfdomLog : public console_bridge::OutputHandler {
 public:
  UrdfdomLog() { console_bridge::useOutputHandler(this); }
  ~UrdfdomLog() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomLog(const UrdfdomLog&) = delete;
  UrdfdomLog& operator=(const UrdfdomLog&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    auto& to = level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR ? errors : warnings;
    to += (to.empty() ? "" : "; ") + text;
  }
  std::string errors, warnings;
};

/// One urdfdom parse: the model (null if refused) and what urdfdom logged.
/// urdfdom logs some errors (a NaN mass or inertia entry) and still returns
/// a model with zeros in their place: any logged error counts as a refusal.
struct Attempt {
  urdf::ModelInterfaceSharedPtr model;
  std::string errors, warnings;
  bool ok() const { return model && errors.empty(); }
};

Attempt attempt(const std::string& xml) {
  UrdfdomLog log;
  Attempt a;
  try {
    a.model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    a.errors = e.what();
  }
  a.errors = log.errors + (log.errors.empty() || a.errors.empty() ? "" : "; ") + a.errors;
  a.warnings = log.warnings;
  if (!a.model && a.errors.empty()) a.errors = "no reason given";
  return a;
}

bool isGeometry(const TiXmlNode* n) {
  const TiXmlElement* e = n->ToElement();
  return e && (std::string(e->Value()) == "visual" || std::string(e->Value()) == "collision");
}

bool hasGeometry(const TiXmlElement* link) {
  for (const TiXmlNode* c = link->FirstChild(); c; c = c->NextSibling())
    if (isGeometry(c)) return true;
  return false;
}

std::string print(const TiXmlNode& node) {
  TiXmlPrinter printer;
  node.Accept(&printer);
  return printer.CStr();
}

/// The link `link` alone in a robot, with the file's global materials that
/// its visuals name: urdfdom parses its visuals and collisions as in the
/// whole file (and the probe stays the size of the link).
std::string probeRobot(const TiXmlElement* robot, const TiXmlElement* link) {
  std::set<std::string> named;
  for (const TiXmlElement* v = link->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual"))
    for (const TiXmlElement* m = v->FirstChildElement("material"); m; m = m->NextSiblingElement("material"))
      if (const char* name = m->Attribute("name")) named.insert(name);
  std::string xml = "<robot name=\"probe\">";
  for (const TiXmlElement* m = robot->FirstChildElement("material"); m; m = m->NextSiblingElement("material")) {
    const char* name = m->Attribute("name");
    if (name && named.erase(name)) xml += print(*m);
  }
  return xml + print(*link) + "</robot>";
}

/// `doc` without the <visual> and <collision> elements of its links, and a
/// warning for each link whose own elements urdfdom refuses.
std::string stripGeometry(TiXmlDocument& doc, const std::string& source, std::vector<std::string>& warnings) {
  TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return print(doc);
  for (TiXmlElement* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
    if (!hasGeometry(link)) continue;
    const Attempt probe = attempt(probeRobot(robot, link));
    const char* name = link->Attribute("name");
    if (!probe.ok())
      warnings.push_back(source + ": link '" + (name ? name : "?") +
                         "': its <visual>/<collision> elements are ignored (the model uses neither): urdfdom "
                         "reports: " +
                         probe.errors);
    for (TiXmlNode* c = link->FirstChild(); c;) {
      TiXmlNode* next = c->NextSibling();
      if (isGeometry(c)) link->RemoveChild(c);
      c = next;
    }
  }
  return print(doc);
}

}  // namespace

ParsedUrdf parseUrdf(const std::string& urdf_xml, const std::string& source) {
  static std::mutex console_bridge_mutex;
  const std::lock_guard<std::mutex> lock(console_bridge_mutex);
  ParsedUrdf out;
  Attempt full = attempt(urdf_xml);
  if (!full.ok()) {
    TiXmlDocument doc;
    doc.Parse(urdf_xml.c_str());
    std::vector<std::string> geometry_warnings;
    const Attempt stripped = doc.Error() ? full : attempt(stripGeometry(doc, source, geometry_warnings));
    if (!stripped.ok())  // the defect is not (only) in visuals or collisions: name what remains
      throw InputError(source + ": URDF could not be parsed: urdfdom reports: " + stripped.errors);
    if (geometry_warnings.empty())  // every link parses alone: name urdfdom's own reason
      geometry_warnings.push_back(source + ": <visual>/<collision> elements are ignored: urdfdom reports: " +
                                  full.errors);
    out.warnings = geometry_warnings;
    full.model = stripped.model;
    full.warnings = stripped.warnings;
  }
  if (!full.warnings.empty()) out.warnings.push_back(source + ": urdfdom warns: " + full.warnings);
  out.model = full.model;
  return out;
}

std::map<std::string, LimitAttributes> limitAttributes(const std::string& urdf_xml) {
  std::map<std::string, LimitAttributes> out;
  TiXmlDocument doc;
  doc.Parse(urdf_xml.c_str());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return out;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const TiXmlElement* limit = j->FirstChildElement("limit");
    if (name && limit)
      out[name] = {limit->Attribute("lower") != nullptr, limit->Attribute("upper") != nullptr,
                   limit->Attribute("velocity") != nullptr};
  }
  return out;
}

}  // namespace dircon::multibody::detail
