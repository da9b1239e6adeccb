#include "experiment/provenance.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <thread>

#include <Eigen/Core>

#include "experiment/files.h"
#include "multibody/model.h"
#include "trajectory/model_hash.h"
#if __has_include(<coin/IpoptConfig.h>)
#include <coin/IpoptConfig.h>
#endif
#if __has_include(<sundials/sundials_config.h>)
#include <sundials/sundials_config.h>
#endif

// Versions CMake knows and the headers do not (see CMakeLists.txt).
#ifndef DIRCON_SIMBODY_VERSION
#define DIRCON_SIMBODY_VERSION "unknown"
#endif
#ifndef DIRCON_URDFDOM_VERSION
#define DIRCON_URDFDOM_VERSION "unknown"
#endif
#ifndef DIRCON_URDFDOM_HEADERS_VERSION
#define DIRCON_URDFDOM_HEADERS_VERSION "unknown"
#endif
#ifndef DIRCON_YAMLCPP_VERSION
#define DIRCON_YAMLCPP_VERSION "unknown"
#endif
#ifndef DIRCON_IPOPT_PKG_VERSION
#define DIRCON_IPOPT_PKG_VERSION "unknown"
#endif
#ifndef DIRCON_COMPILER_ID
#define DIRCON_COMPILER_ID "unknown"
#endif
#ifndef DIRCON_COMPILER_VERSION
#define DIRCON_COMPILER_VERSION __VERSION__
#endif
#ifndef DIRCON_BUILD_TYPE
#define DIRCON_BUILD_TYPE "unknown"
#endif

namespace dircon::experiment {

namespace {
/// stdout of a shell command, trailing newline removed; "" on failure.
std::string commandOutput(const std::string& cmd, bool* ok) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) {
    *ok = false;
    return out;
  }
  char buf[256];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  *ok = ::pclose(p) == 0;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

nlohmann::json gitState(const std::string& source_dir) {
  const std::string git = "git -C " + shellQuote(source_dir) + " ";
  bool ok = false;
  const std::string commit = commandOutput(git + "rev-parse HEAD 2>/dev/null", &ok);
  if (!ok || commit.size() != 40) return {{"commit", "unknown"}, {"dirty", nullptr}};
  const std::string status = commandOutput(git + "status --porcelain --untracked-files=no 2>/dev/null", &ok);
  return {{"commit", commit}, {"dirty", ok ? nlohmann::json(!status.empty()) : nlohmann::json(nullptr)}};
}

nlohmann::json fileGitState(const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path abs = fs::weakly_canonical(fs::absolute(file), ec);
  const std::string git = "git -C " + shellQuote(abs.parent_path().string()) + " ";
  bool ok = false;
  const std::string top = commandOutput(git + "rev-parse --show-toplevel 2>/dev/null", &ok);
  if (!ok || top.empty()) return {{"repository", nullptr}, {"tracked", false}, {"unmodified", nullptr}};
  const std::string name = shellQuote(abs.filename().string());
  commandOutput(git + "ls-files --error-unmatch -- " + name + " >/dev/null 2>&1", &ok);
  if (!ok) return {{"repository", top}, {"tracked", false}, {"unmodified", nullptr}};
  bool clean = false;
  commandOutput(git + "diff --quiet HEAD -- " + name + " 2>/dev/null", &clean);
  return {{"repository", top}, {"tracked", true}, {"unmodified", clean}};
}

nlohmann::json robotProvenance(const ResolvedRobot& robot) {
  // robot.model_file is <dir>/model.yaml (Config::robotModelFile).
  const trajectory::ModelFileHash hash = trajectory::hashModelFiles(robot.model_file);
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [name, sha] : hash.files) files[name] = sha;
  nlohmann::json out = {{"path", robot.dir}, {"model_sha256", hash.sha256}, {"files", files}};
  // What the loader changed or ignored: the opt-in inertia repair (each link
  // with its principal moments before and after) and every load warning.
  try {
    const multibody::Model model = multibody::loadModel(robot.model_file);
    nlohmann::json repairs = nlohmann::json::array();
    for (const auto& r : model.inertia_repairs)
      repairs.push_back({{"link", r.link},
                         {"moments_before", {r.before(0), r.before(1), r.before(2)}},
                         {"moments_after", {r.after(0), r.after(1), r.after(2)}}});
    out["inertia_repair"] = {{"mode", model.inertia_repair}, {"links", repairs}};
    out["load_warnings"] = model.warnings;
  } catch (const std::exception& e) {  // the run reports why; the record says it too
    out["load_error"] = e.what();
  }
  return out;
}

std::vector<std::string> modifiedTreeReasons(const nlohmann::json& p) {
  std::vector<std::string> why;
  const auto flag = [&](const char* a, const char* b) {
    return p.contains(a) && p[a].is_object() && p[a].contains(b) && p[a][b].is_boolean() ? std::optional<bool>(p[a][b].get<bool>())
                                                                                          : std::nullopt;
  };
  const auto text = [&](const char* a, const char* b) {
    return p.contains(a) && p[a].is_object() && p[a].contains(b) && p[a][b].is_string() ? p[a][b].get<std::string>() : "";
  };
  if (flag("git", "dirty").value_or(false)) why.push_back("tracked files of the source tree were modified at run time");
  if (flag("build", "dirty").value_or(false)) why.push_back("the program was built from a tree with modified tracked files");
  const std::string built = text("build", "commit"), ran = text("git", "commit");
  if (!built.empty() && !ran.empty() && built != "unknown" && ran != "unknown" && built != ran)
    why.push_back("the program was built at commit " + built.substr(0, 12) + " but ran in a tree at " + ran.substr(0, 12));
  if (p.contains("config_git") && p["config_git"].is_object()) {
    if (!flag("config_git", "tracked").value_or(true)) why.push_back("the config file is not tracked by git");
    else if (!flag("config_git", "unmodified").value_or(true)) why.push_back("the config file has uncommitted changes");
  }
  return why;
}

nlohmann::json dependencyVersions() {
  nlohmann::json d;
  d["eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
               std::to_string(EIGEN_MINOR_VERSION);
#ifdef IPOPT_VERSION
  d["ipopt"] = IPOPT_VERSION;
#else
  d["ipopt"] = DIRCON_IPOPT_PKG_VERSION;
#endif
#ifdef SUNDIALS_VERSION
  d["sundials"] = SUNDIALS_VERSION;
#else
  d["sundials"] = "unknown";
#endif
  d["simbody"] = DIRCON_SIMBODY_VERSION;
  d["urdfdom"] = DIRCON_URDFDOM_VERSION;
  d["urdfdom_headers"] = DIRCON_URDFDOM_HEADERS_VERSION;
  d["yaml-cpp"] = DIRCON_YAMLCPP_VERSION;
  d["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
                       "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  return d;
}

nlohmann::json linearAlgebraLibraries() {
  std::set<std::string> blas, lapack, mumps;
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    const auto slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    const std::string name = std::filesystem::path(path).filename().string();
    if (name.find(".so") == std::string::npos) continue;
    if (name.find("lapack") != std::string::npos)
      lapack.insert(path);
    else if (name.find("blas") != std::string::npos || name.find("blis") != std::string::npos)
      blas.insert(path);
    else if (name.find("mumps") != std::string::npos)
      mumps.insert(path);
  }
  auto list = [](const std::set<std::string>& s) { return nlohmann::json(std::vector<std::string>(s.begin(), s.end())); };
  return {{"blas", list(blas)}, {"lapack", list(lapack)}, {"mumps", list(mumps)}};
}

nlohmann::json buildInfo() {
#ifdef NDEBUG
  const bool ndebug = true;
#else
  const bool ndebug = false;
#endif
  return {{"compiler", {{"id", DIRCON_COMPILER_ID}, {"version", DIRCON_COMPILER_VERSION}}},
          {"build_type", DIRCON_BUILD_TYPE},
          {"ndebug", ndebug}};
}

nlohmann::json machineInfo() {
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::string cpu = "unknown";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(line.find_first_not_of(" \t", colon + 1));
      break;
    }
  }
  struct utsname u {};
  const std::string os = ::uname(&u) == 0 ? std::string(u.sysname) + " " + u.release : "unknown";
  return {{"hostname", host[0] ? host : "unknown"},
          {"cpu_model", cpu},
          {"cores", std::thread::hardware_concurrency()},
          {"os", os}};
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json collectProvenance(const RunInfo& run, const std::string& source_dir) {
  nlohmann::json p;
  p["experiment"] = run.kind;
  p["name"] = run.name;
  p["tier"] = run.tier;
  p["seed"] = run.seed;
  p["config_file"] = run.config_file;
  p["config_text"] = run.config_text;
  p["config_sha256"] = sha256Hex(run.config_text);
  p["config_git"] = fileGitState(run.config_file);
  nlohmann::json robots = nlohmann::json::object();
  for (const auto& [value, robot] : run.robots) robots[value] = robotProvenance(robot);
  p["robots"] = robots;
  p["invocation"] = run.invocation;
  p["wall_time_s"] = run.wall_time_s;
  p["failures"] = run.failures;
  if (!run.campaign.is_null()) p["campaign"] = run.campaign;
  p["date_utc"] = utcNow();
  p["git"] = gitState(source_dir);
  p["build"] = buildInfo();
  p["build"].update(buildCommit());
  p["dependencies"] = dependencyVersions();
  p["linear_algebra"] = linearAlgebraLibraries();
  p["machine"] = machineInfo();
  p["modified_tree"] = modifiedTreeReasons(p);
  return p;
}

}  // namespace dircon::experiment
