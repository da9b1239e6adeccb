#include "experiment/campaign.h"

#include <signal.h>

#include <cstdlib>

#include "common/error.h"
#include "experiment/files.h"
#include "experiment/provenance.h"
#include "experiment/slurm.h"

namespace dircon::experiment {
namespace fs = std::filesystem;

namespace {

const char* modeName(CampaignMode m) {
  switch (m) {
    case CampaignMode::kLocal: return "local";
    case CampaignMode::kSlurm: return "slurm";
    case CampaignMode::kMerge: return "merge";
    case CampaignMode::kSlurmTask: return "slurm_task";
  }
  return "?";
}

std::string subRunName(int call, int index) { return std::to_string(call) + "." + std::to_string(index); }

/// DIRCON_FAULT_SUBRUN=<call>.<index>: the process about to compute that
/// sub-run kills itself with SIGKILL (fault injection for the tests of a
/// worker, a run or a Slurm task that dies; documented in experiments/README.md).
void injectFault(int call, int index) {
  const char* fault = std::getenv("DIRCON_FAULT_SUBRUN");
  if (fault && subRunName(call, index) == fault) ::raise(SIGKILL);
}

size_t storedCount(const fs::path& dir) {
  size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "subruns", ec)) n += e.path().extension() == ".json";
  return n;
}

}  // namespace

fs::path campaignDir(const fs::path& parent, const std::string& name) { return parent / ("." + name + ".campaign"); }

Campaign::Campaign(fs::path dir, nlohmann::json manifest, CampaignOptions options, std::ostream& log)
    : dir_(std::move(dir)), manifest_(std::move(manifest)), opt_(std::move(options)), log_(log) {
  const fs::path file = dir_ / "manifest.json";
  std::error_code ec;
  const bool stored = fs::is_regular_file(file, ec);
  const bool reads_store = opt_.mode == CampaignMode::kMerge || opt_.mode == CampaignMode::kSlurmTask;
  if (!stored) {
    if (reads_store)
      throw InputError(dir_.string() + ": no campaign to " +
                       (opt_.mode == CampaignMode::kMerge ? "merge" : "compute a chunk of") +
                       " (a run with --slurm or an interrupted run makes one)");
    if (fs::exists(dir_, ec)) fs::remove_all(dir_, ec);  // made but never given its manifest: holds nothing
    if (opt_.resume) log_ << "dircon: --resume: no stored campaign in " << dir_.string() << "; starting one\n";
    return;
  }
  if (opt_.fresh && !reads_store) {
    log_ << "dircon: --fresh: discarded the stored campaign " << dir_.string() << " (" << storedCount(dir_)
         << " sub-runs)\n";
    fs::remove_all(dir_);
    return;
  }
  const nlohmann::json old = readJsonFile(file, "a campaign manifest");
  if (!old.is_object())
    throw InputError(file.string() + ": not a campaign manifest (a JSON object expected); give --fresh to discard " +
                     dir_.string());
  const nlohmann::json stored_identity = old.value("identity", nlohmann::json::object());
  if (!reads_store && !opt_.resume)
    throw InputError(dir_.string() + ": holds an interrupted campaign of this experiment (" +
                     std::to_string(storedCount(dir_)) + " sub-runs stored, tier " +
                     stored_identity.value("tier", nlohmann::json("?")).dump() + ", seed " +
                     stored_identity.value("seed", nlohmann::json("?")).dump() + ", started " +
                     old.value("started_utc", std::string("?")) +
                     "); give --resume to continue it, or --fresh to discard it");
  for (const auto& [key, value] : manifest_.at("identity").items())
    if (stored_identity.value(key, nlohmann::json()) != value)
      throw InputError(dir_.string() + ": the stored campaign is of another run (" + key + " " +
                       stored_identity.value(key, nlohmann::json()).dump() +
                       ", this run " + value.dump() + "); give --fresh to discard it, or run it as it was started");
  manifest_["started_utc"] = old.value("started_utc", utcNow());
  created_ = resumed_ = true;
  log_ << "dircon: " << (opt_.mode == CampaignMode::kMerge ? "merging" : "resuming") << " the campaign in "
       << dir_.string() << ": " << storedCount(dir_) << " sub-runs stored\n";
}

void Campaign::create() {
  if (created_) return;
  fs::create_directories(dir_ / "subruns");
  if (!manifest_.contains("started_utc")) manifest_["started_utc"] = utcNow();
  writeTextFileAtomic(dir_ / "manifest.json", manifest_.dump(2) + "\n", "the campaign manifest");
  created_ = true;
}

std::optional<TaskOutcome> Campaign::load(int call, int index) const {
  const fs::path file = dir_ / "subruns" / (subRunName(call, index) + ".json");
  std::error_code ec;
  if (!created_ || !fs::is_regular_file(file, ec)) return std::nullopt;
  const nlohmann::json j = readJsonFile(file, "a stored sub-run");
  TaskOutcome o;
  o.ok = j.at("ok").get<bool>();
  (o.ok ? o.output : o.error) = j.at(o.ok ? "output" : "error").get<std::string>();
  return o;
}

void Campaign::save(int call, int index, const TaskOutcome& o) const {
  const nlohmann::json j = {{"ok", o.ok}, {o.ok ? "output" : "error", o.ok ? o.output : o.error}};
  writeTextFileAtomic(dir_ / "subruns" / (subRunName(call, index) + ".json"), j.dump() + "\n", "a stored sub-run");
}

std::vector<TaskOutcome> Campaign::run(int call, int n, int workers, const std::function<std::string(int)>& task,
                                       const TaskProgress& progress) {
  subruns_ += n;
  std::vector<TaskOutcome> out(n);
  std::vector<int> todo;
  for (int i = 0; i < n; ++i) {
    if (auto stored = load(call, i)) out[i] = std::move(*stored);
    else todo.push_back(i);
  }
  from_store_ += n - static_cast<int>(todo.size());
  int done = 0;
  const auto report = [&](int i) {
    if (progress) progress(i, out[i], ++done);
  };
  setResumedTasks(n - static_cast<int>(todo.size()));
  for (int i = 0, t = 0; i < n; ++i) {
    if (t < static_cast<int>(todo.size()) && todo[t] == i) ++t;
    else report(i);
  }
  if (!todo.empty()) {
    if (opt_.mode == CampaignMode::kLocal) {
      computeLocal(call, todo, workers, task, out, report);
    } else if (opt_.mode == CampaignMode::kSlurmTask) {
      if (call != opt_.task_call)
        throw std::runtime_error("slurm task: call " + std::to_string(call) + " has " + std::to_string(todo.size()) +
                                 " sub-runs missing from " + dir_.string() + " before this task's call " +
                                 std::to_string(opt_.task_call));
      computeTaskChunk(call, task);
    } else {
      std::vector<std::string> why(todo.size(), "not in the store: no process finished it");
      if (opt_.mode == CampaignMode::kSlurm) why = submit(call, todo);
      std::vector<Missing> missing;
      for (size_t t = 0; t < todo.size(); ++t) {
        if (auto stored = load(call, todo[t])) out[todo[t]] = std::move(*stored);
        else missing.push_back({call, todo[t], why[t]});
      }
      computed_ += static_cast<int>(todo.size() - missing.size());
      markMissing(missing, out);
      for (int i : todo) report(i);
    }
  }
  setResumedTasks(0);
  if (opt_.mode == CampaignMode::kSlurmTask && call == opt_.task_call) throw SlurmTaskDone{};
  return out;
}

void Campaign::computeLocal(int call, const std::vector<int>& todo, int workers,
                            const std::function<std::string(int)>& task, std::vector<TaskOutcome>& out,
                            const std::function<void(int)>& report) {
  create();
  workers_ = resolveWorkers(opt_.workers ? *opt_.workers : workers);
  runTasks(
      static_cast<int>(todo.size()), workers_,
      [&](int j) {
        injectFault(call, todo[j]);
        return task(todo[j]);
      },
      [&](int j, const TaskOutcome& o, int) {
        out[todo[j]] = o;
        if (!o.worker_died) save(call, todo[j], o);
        ++computed_;
        report(todo[j]);
      });
}

void Campaign::computeTaskChunk(int call, const std::function<std::string(int)>& task) {
  const nlohmann::json todo = readJsonFile(dir_ / ("stage" + std::to_string(call) + ".todo.json"), "a stage's to-do list");
  const std::vector<int> indices = todo.at("indices").get<std::vector<int>>();
  const int chunk = todo.at("chunk_size").get<int>();
  const size_t first = static_cast<size_t>(opt_.task_id) * chunk;
  for (size_t t = first; t < indices.size() && t < first + chunk; ++t) {
    const int i = indices[t];
    if (load(call, i)) continue;
    injectFault(call, i);
    const TaskOutcome o = runTasks(1, 1, [&](int) { return task(i); })[0];  // in this process
    save(call, i, o);
    ++computed_;
    log_ << "dircon: slurm task " << opt_.task_id << ": stored sub-run " << subRunName(call, i)
         << (o.ok ? "" : " (failed: " + o.error + ")") << std::endl;
  }
}

std::vector<std::string> Campaign::submit(int call, const std::vector<int>& todo) {
  create();
  const int chunk = opt_.slurm.chunk_size;
  const int tasks = (static_cast<int>(todo.size()) + chunk - 1) / chunk;
  writeTextFileAtomic(dir_ / ("stage" + std::to_string(call) + ".todo.json"),
                      nlohmann::json{{"indices", todo}, {"chunk_size", chunk}}.dump() + "\n", "a stage's to-do list");
  const std::string name = manifest_.at("identity").at("name").get<std::string>();
  log_ << "dircon: call " << call << ": submitting " << todo.size() << " sub-runs as a Slurm array job of " << tasks
       << " task(s), " << chunk << " sub-run(s) each" << std::endl;
  std::string error;
  const std::string job = submitArrayJob(dir_, call, tasks, name, opt_.slurm, error);
  if (job.empty()) {
    log_ << "dircon: the submission failed: " << error << std::endl;
    return std::vector<std::string>(todo.size(), "the Slurm submission failed (" + error + ")");
  }
  log_ << "dircon: Slurm job " << job << " ended" << std::endl;
  jobs_.push_back({{"call", call}, {"job_id", job}, {"array_tasks", tasks}, {"subruns", todo.size()}});
  std::vector<std::string> why;
  for (size_t t = 0; t < todo.size(); ++t) {
    const int task_id = static_cast<int>(t) / chunk;
    why.push_back("Slurm job " + job + " array task " + std::to_string(task_id) + " left no result (its log: " +
                  taskLogFile(dir_, call, task_id).string() + ")");
  }
  return why;
}

void Campaign::markMissing(const std::vector<Missing>& missing, std::vector<TaskOutcome>& out) {
  if (missing.empty()) return;
  if (!opt_.allow_missing) {
    std::string text = std::to_string(missing.size()) + " sub-run(s) missing, no results written:";
    for (const Missing& m : missing) text += "\n  sub-run " + subRunName(m.call, m.index) + ": " + m.reason;
    text += "\nthe finished ones are kept in " + dir_.string() +
            "; --resume computes the missing ones again, --allow-missing writes the results with them marked failed";
    throw MissingSubRuns(text);
  }
  for (const Missing& m : missing) {
    out[m.index] = TaskOutcome{false, "", "missing: " + m.reason, false};
    missing_.push_back(m);
    log_ << "dircon: sub-run " << subRunName(m.call, m.index) << " MISSING (--allow-missing): " << m.reason << "\n";
  }
}

nlohmann::json Campaign::provenance() const {
  nlohmann::json missing = nlohmann::json::array();
  for (const Missing& m : missing_) missing.push_back({{"subrun", subRunName(m.call, m.index)}, {"reason", m.reason}});
  nlohmann::json j = {{"mode", modeName(opt_.mode)}, {"dir", dir_.string()}, {"resumed", resumed_},
                      {"subruns", subruns_},        {"from_store", from_store_}, {"computed", computed_},
                      {"workers", workers_},        {"missing", missing}};
  if (opt_.mode == CampaignMode::kSlurm)
    j["slurm"] = {{"partition", opt_.slurm.partition}, {"chunk_size", opt_.slurm.chunk_size},
                  {"sbatch_options", opt_.slurm.sbatch_options}, {"jobs", jobs_}};
  return j;
}

void Campaign::remove() {
  std::error_code ec;
  if (created_) fs::remove_all(dir_, ec);
  created_ = false;
}

}  // namespace dircon::experiment
