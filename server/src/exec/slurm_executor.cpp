#include "exec/slurm_executor.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "daemon/log.h"
#include "exec/subprocess.h"
#include "wetgran/run/run_cost.h"
#include "wetgran/support/atomic_file.h"
#include "wetgran/run/run_result.h"
#include "exec/slurm_task_script.h"
#include "exec/worker_files.h"

namespace wetgran::server {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------------
// pure helpers
namespace slurm {

double estimated_seconds(const RunSpec& s) { return estimate_cost(s).cpu_seconds; }

long time_limit_minutes(double expected_seconds, double margin) {
  const double seconds = std::max(1.0, margin) * std::max(0.0, expected_seconds) + 120.0;
  return std::max(1L, static_cast<long>(std::ceil(seconds / 60.0)));
}

int cpus_per_task(const RunSpec& spec, int configured) { return std::max({1, configured, spec.threads}); }

namespace {
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) out.push_back(line);
  }
  return out;
}
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}
}  // namespace

std::vector<JobInfo> parse_squeue(const std::string& text) {
  std::vector<JobInfo> out;
  for (const auto& line : lines_of(text)) {
    auto f = split(line, '|');
    if (f.size() < 2) continue;
    out.push_back({f[0], f[1], f.size() > 2 ? f[2] : "", ""});
  }
  return out;
}

std::vector<JobInfo> parse_scontrol(const std::string& text) {
  std::vector<JobInfo> out;
  for (const auto& line : lines_of(text)) {
    std::map<std::string, std::string> kv;
    std::istringstream in(line);
    std::string word;
    while (in >> word) {
      auto eq = word.find('=');
      if (eq != std::string::npos) kv[word.substr(0, eq)] = word.substr(eq + 1);
    }
    if (!kv.count("JobId") || !kv.count("JobState")) continue;
    JobInfo j;
    j.id = kv["JobId"];
    if (kv.count("ArrayJobId") && kv.count("ArrayTaskId") && kv["ArrayTaskId"].find_first_of("[-,%") == std::string::npos)
      j.id = kv["ArrayJobId"] + "_" + kv["ArrayTaskId"];
    j.state = kv["JobState"];
    j.reason = kv.count("Reason") ? kv["Reason"] : "";
    j.exit_code = kv.count("ExitCode") ? kv["ExitCode"] : "";
    out.push_back(j);
  }
  return out;
}

std::vector<JobInfo> parse_sacct(const std::string& text) {
  std::vector<JobInfo> out;
  for (const auto& line : lines_of(text)) {
    if (line.rfind("sacct:", 0) == 0) continue;  // "sacct: error: Unknown type ..." (jobcomp/filetxt)
    auto f = split(line, '|');
    if (f.size() < 2 || f[0].empty()) continue;
    out.push_back({f[0], f[1], "", f.size() > 2 ? f[2] : ""});
  }
  return out;
}

bool resubmittable(const std::string& state, bool checkpoints) {
  const auto s = job_state(state);
  return s && ((*s == JobState::Timeout && checkpoints) || *s == JobState::Preempted || *s == JobState::NodeFail);
}

std::string failure_reason(const JobInfo& info, const std::string& log_tail) {
  const std::string s(state_word(info.state));
  const std::string job = "Slurm job " + info.id;
  std::string what = s.empty() ? job + " ended without a result" : job + " ended in state " + s;
  if (const auto state = job_state(s)) {
    switch (*state) {
      case JobState::Timeout: what = job + " reached its time limit (TIMEOUT)"; break;
      case JobState::NodeFail: what = job + " failed: its node failed (NODE_FAIL)"; break;
      case JobState::OutOfMemory: what = job + " ran out of memory (OUT_OF_MEMORY)"; break;
      case JobState::Preempted: what = job + " was preempted (PREEMPTED)"; break;
      case JobState::Cancelled: what = job + " was cancelled outside wetgran (CANCELLED)"; break;
      default: break;
    }
  }
  if (!info.exit_code.empty() && info.exit_code != "0:0") what += ", exit code " + info.exit_code;
  if (!info.reason.empty() && info.reason != "None") what += ", reason " + info.reason;
  if (!log_tail.empty()) what += "; worker: " + log_tail;
  return what;
}

}  // namespace slurm

// ---------------------------------------------------------------------------------------------------
namespace {

// How messages name the Slurm job of a run whose job record was lost (Stage::ResultOnly).
constexpr const char* kUnknownJob = "?";

// sbatch of a job array: attempts tries, a pause of 1, 2, ... s between them; the last answer.
CommandResult run_with_retries(const std::vector<std::string>& argv, int attempts) {
  CommandResult r;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    r = run_command(argv, std::chrono::seconds(60));
    if (r.ok()) break;
    std::this_thread::sleep_for(std::chrono::seconds(1 + attempt));
  }
  return r;
}

// The status of the result the run's worker wrote; nullopt when there is none, or its stored form cannot be used.
std::optional<RunStatus> finished_status(const std::filesystem::path& dir) {
  try {
    const auto result = read_stored_result(dir, false);
    if (!result) return std::nullopt;
    return run_status_from_string(result->fields.value("status", std::string()));
  } catch (const StoredResultError&) {
    return std::nullopt;
  }
}

// How long a final state of a task whose worker was stopped by a signal must last before the run is
// finished or submitted again: Slurm shows one for a moment while it requeues the task.
constexpr std::chrono::seconds kInterruptedGrace{5};

// Whether the run's worker wrote a "cancelled" result: it was stopped by a signal (and checkpointed).
bool interrupted_worker(const std::filesystem::path& dir) {
  const auto status = finished_status(dir);
  return status && *status == RunStatus::Cancelled;
}

bool valid_run_id(const std::string& id) {
  return !id.empty() && id.size() <= 64 &&
         std::all_of(id.begin(), id.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'; });
}

}  // namespace

SlurmExecutor::SlurmExecutor(SlurmOptions options, ExecutorSink& sink) : options_(std::move(options)), sink_(sink) {
  options_.spool = fs::absolute(options_.spool);
  fs::create_directories(options_.spool / "runs");
  fs::create_directories(options_.spool / "batches");
  if (!options_.final_checkpoints.empty()) {
    options_.final_checkpoints = fs::absolute(options_.final_checkpoints);
    fs::create_directories(options_.final_checkpoints);
  }
  if (options_.max_jobs == 0) options_.max_jobs = 1;
  cleanup_orphans();
  last_cleanup_ = std::chrono::steady_clock::now();
  thread_ = std::thread([this] { loop(); });
}

SlurmExecutor::~SlurmExecutor() { shutdown(); }

std::optional<std::string> SlurmExecutor::check_reachable(const SlurmOptions& o) {
  auto r = run_command({o.squeue, "-h", "-o", "%i"}, std::chrono::seconds(30));
  if (!r.ok()) return "squeue does not answer (" + r.summary() + "); is SLURM_CONF set and slurmctld up?";
  return std::nullopt;
}

fs::path SlurmExecutor::run_dir(const std::string& run_id) const { return options_.spool / "runs" / run_id; }

bool SlurmExecutor::submit(ExecutorJob job) {
  if (!valid_run_id(job.run_id)) return false;
  std::unique_lock<std::mutex> lk(mu_);
  if (stopping_ || tracked_.size() >= options_.max_jobs || tracked_.count(job.run_id)) return false;
  Tracked t;
  t.dir = run_dir(job.run_id);
  t.since = std::chrono::steady_clock::now();
  const std::string id = job.run_id;
  t.job = std::move(job);
  const auto rec = read_json(t.dir / "slurm.json");
  if (rec && rec->is_object()) t.resubmits = rec->value("resubmits", 0);
  if (rec && rec->is_object() && rec->contains("job")) {
    // Submitted by an earlier daemon: re-attach instead of submitting again.
    t.task = Task{rec->value("job", std::string()), rec->value("array", std::string())};
    t.batch = rec->value("batch", std::string());
    t.stage = slurm::Stage::Submitted;
    const std::string sid = t.task->id;
    tracked_.emplace(id, std::move(t));
    lk.unlock();
    Log::info("run " + id + ": re-attached to Slurm job " + sid);
    cv_.notify_all();
    return true;
  }
  if (fs::exists(t.dir / kResultFile)) {
    t.stage = slurm::Stage::ResultOnly;  // finished, its record lost: ingest the result at the next poll
    tracked_.emplace(id, std::move(t));
    return true;
  }
  tracked_.emplace(id, std::move(t));
  if (unsubmitted_.empty()) first_unsubmitted_ = std::chrono::steady_clock::now();
  unsubmitted_.push_back(id);
  lk.unlock();
  cv_.notify_all();
  return true;
}

void SlurmExecutor::loop() {
  auto last_poll = std::chrono::steady_clock::now() - options_.poll_interval;
  std::unique_lock<std::mutex> lk(mu_);
  while (!stopping_) {
    const auto now = std::chrono::steady_clock::now();
    auto next = last_poll + options_.poll_interval;
    if (!unsubmitted_.empty()) next = std::min(next, first_unsubmitted_ + options_.batch_window);
    cv_.wait_until(lk, next, [&] { return stopping_; });
    if (stopping_) break;
    const auto t = std::chrono::steady_clock::now();
    if (!unsubmitted_.empty() &&
        (t >= first_unsubmitted_ + options_.batch_window || unsubmitted_.size() >= options_.max_array)) {
      std::vector<std::string> ids;
      const std::size_t n = std::min(unsubmitted_.size(), options_.max_array);
      ids.assign(unsubmitted_.begin(), unsubmitted_.begin() + static_cast<long>(n));
      unsubmitted_.erase(unsubmitted_.begin(), unsubmitted_.begin() + static_cast<long>(n));
      first_unsubmitted_ = t;
      lk.unlock();
      flush_batches(ids);
      lk.lock();
      continue;
    }
    if (t >= last_poll + options_.poll_interval) {
      last_poll = t;
      lk.unlock();
      try {
        handle_cancels();
        poll_once();
        if (t - last_cleanup_ > std::chrono::seconds(30)) {
          cleanup_orphans();
          last_cleanup_ = t;
        }
      } catch (const std::exception& e) {
        Log::error(std::string("slurm: poll failed: ") + e.what());
      }
      lk.lock();
    }
    (void)now;
  }
}

void SlurmExecutor::flush_batches(const std::vector<std::string>& ids) {
  std::map<int, std::vector<std::string>> by_cpus;  // in submission order within each
  {
    std::lock_guard<std::mutex> g(mu_);
    for (const auto& id : ids)
      if (auto it = tracked_.find(id); it != tracked_.end())
        by_cpus[slurm::cpus_per_task(it->second.job.spec, options_.cpus_per_task)].push_back(id);
  }
  for (auto& [cpus, group] : by_cpus) {
    try {
      flush_batch(std::move(group), cpus);
    } catch (const std::exception& e) {
      Log::error(std::string("slurm: submitting a batch failed: ") + e.what());
    }
  }
}

void SlurmExecutor::flush_batch(std::vector<std::string> ids, int cpus) {
  static std::atomic<unsigned> counter{0};
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                      std::chrono::system_clock::now().time_since_epoch()).count();
  const std::string batch = "b" + std::to_string(ms) + "-" + std::to_string(::getpid()) + "-" + std::to_string(++counter);
  const fs::path bdir = options_.spool / "batches" / batch;
  fs::create_directories(bdir);

  double expected = 0;
  const std::vector<std::string> keep = prepare_runs(ids, expected);
  if (keep.empty()) {
    fs::remove_all(bdir);
    return;
  }
  std::string list;
  for (const auto& id : keep) list += id + "\n";
  support::write_atomically(bdir / "runs.list", list);
  support::write_atomically(bdir / "task.sh", slurm::task_script(bdir / "runs.list", options_.spool / "runs", options_.wgsim));
  fs::permissions(bdir / "task.sh", fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                        fs::perms::others_read | fs::perms::others_exec);

  const long minutes = options_.time_limit_minutes
                           ? std::max(1L, static_cast<long>(std::ceil(*options_.time_limit_minutes)))
                           : slurm::time_limit_minutes(expected, options_.time_margin);
  const auto array_id = submit_array(bdir, keep, minutes, cpus);
  if (!array_id) {
    fs::remove_all(bdir);
    return;
  }
  record_tasks(keep, *array_id, batch);
  Log::info("slurm: submitted array job " + *array_id + " with " + std::to_string(keep.size()) +
            " tasks (time limit " + std::to_string(minutes) + " min, " + std::to_string(cpus) + " CPUs per task)");
}

std::vector<std::string> SlurmExecutor::prepare_runs(const std::vector<std::string>& ids, double& expected) {
  // Drop runs cancelled meanwhile; write job.json of the others.
  std::vector<std::string> keep;
  for (const auto& id : ids) {
    ExecutorJob job;
    {
      std::lock_guard<std::mutex> g(mu_);
      auto it = tracked_.find(id);
      if (it == tracked_.end()) continue;
      job = it->second.job;
    }
    try {
      // The checkpoint a task of an earlier submission left stays: the new task continues from it.
      const fs::path dir = run_dir(id);
      fs::create_directories(dir);
      for (const char* f : kResultFiles) fs::remove(dir / f);
      for (const char* f : {"progress.json", "worker.log", "parent.json"}) fs::remove(dir / f);
      const WorkerExtension extension = worker_extension(options_.final_checkpoints, job);
      write_worker_inputs(dir, to_json(job.spec), extension);
      std::string args;
      for (const auto& a : worker_args(options_.checkpoint_every_seconds, extension)) {
        if (a.find('\n') != std::string::npos) throw std::runtime_error("a worker argument holds a line break: " + a);
        args += a + "\n";
      }
      support::write_atomically(dir / "worker.args", args);
    } catch (const std::exception& e) {
      ExecutorOutcome o;
      o.error = std::string("cannot prepare the run's spool directory: ") + e.what();
      o.worker_fault = "the spool directory cannot be written";  // the run waits in the queue until it can
      finish(id, std::move(o));
      continue;
    }
    expected = std::max(expected, slurm::estimated_seconds(job.spec));
    keep.push_back(id);
  }
  return keep;
}

std::optional<std::string> SlurmExecutor::submit_array(const fs::path& bdir, const std::vector<std::string>& runs,
                                                       long minutes, int cpus) {
  std::vector<std::string> argv = {options_.sbatch,
                                   "--parsable",
                                   "--array=0-" + std::to_string(runs.size() - 1),
                                   "--job-name=" + options_.job_name,
                                   "--output=" + (bdir / "slurm-%a.out").string(),
                                   "--time=" + std::to_string(minutes),
                                   "--cpus-per-task=" + std::to_string(cpus),
                                   "--chdir=" + bdir.string()};
  if (!options_.partition.empty()) argv.push_back("--partition=" + options_.partition);
  argv.insert(argv.end(), options_.sbatch_args.begin(), options_.sbatch_args.end());
  argv.push_back((bdir / "task.sh").string());

  const CommandResult r = run_with_retries(argv, 3);
  std::string array_id = r.out.substr(0, r.out.find_first_of(";\n "));
  if (r.ok() && !array_id.empty() && std::all_of(array_id.begin(), array_id.end(), ::isdigit)) return array_id;
  const std::string why = "sbatch failed (" + r.summary() + ")";
  Log::error("slurm: " + why + " for " + std::to_string(runs.size()) + " runs");
  for (const auto& id : runs) {
    ExecutorOutcome o;
    o.error = why;
    finish(id, std::move(o));
  }
  return std::nullopt;
}

void SlurmExecutor::record_tasks(const std::vector<std::string>& runs, const std::string& array_id,
                                 const std::string& batch) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string sid = array_id + "_" + std::to_string(i);
    int resubmits = 0;
    {
      std::lock_guard<std::mutex> g(mu_);
      if (auto it = tracked_.find(runs[i]); it != tracked_.end()) resubmits = it->second.resubmits;
    }
    const nlohmann::json rec{{"job", sid},     {"array", array_id},      {"task", i},
                             {"batch", batch}, {"resubmits", resubmits}};
    try {
      support::write_atomically(run_dir(runs[i]) / "slurm.json", rec.dump());
    } catch (const std::exception& e) {
      Log::error(std::string("slurm: cannot record job id: ") + e.what());
    }
    std::lock_guard<std::mutex> g(mu_);
    auto it = tracked_.find(runs[i]);
    if (it == tracked_.end()) continue;
    if (auto next = slurm::next_stage(it->second.stage, slurm::StageEvent::Accepted)) it->second.stage = *next;
    it->second.task = Task{sid, array_id};
    it->second.batch = batch;
    it->second.since = std::chrono::steady_clock::now();
  }
}

void SlurmExecutor::handle_cancels() {
  std::vector<std::string> todo;
  {
    std::lock_guard<std::mutex> g(mu_);
    for (auto& [id, t] : tracked_)
      if (t.job.stop && t.job.stop->load() && slurm::next_stage(t.stage, slurm::StageEvent::Cancel)) todo.push_back(id);
  }
  for (const auto& id : todo) {
    // A stop flag set by a daemon shutdown must not cancel the Slurm job: only a cancelled run does.
    if (options_.still_wanted && options_.still_wanted(id)) continue;
    std::optional<slurm::Stage> stage;
    std::string sid;
    {
      std::lock_guard<std::mutex> g(mu_);
      auto it = tracked_.find(id);
      if (it == tracked_.end()) continue;
      stage = slurm::next_stage(it->second.stage, slurm::StageEvent::Cancel);
      if (!stage) continue;
      it->second.stage = *stage;
      if (it->second.task) sid = it->second.task->id;
      if (auto u = std::find(unsubmitted_.begin(), unsubmitted_.end(), id); u != unsubmitted_.end()) unsubmitted_.erase(u);
    }
    if (*stage == slurm::Stage::Cancelled) {
      ExecutorOutcome o;
      o.has_result = true;
      o.result = {{"status", to_string(RunStatus::Cancelled)}};
      finish(id, std::move(o));
      continue;
    }
    auto r = run_command({options_.scancel, sid}, std::chrono::seconds(30));
    Log::info("run " + id + ": scancel " + sid + (r.ok() ? "" : " (" + r.summary() + ")"));
  }
}

void SlurmExecutor::poll_once() {
  std::vector<Snap> snaps;
  {
    std::lock_guard<std::mutex> g(mu_);
    for (const auto& [id, t] : tracked_)
      if (t.stage != slurm::Stage::Waiting) snaps.push_back({id, t.dir, t.stage, t.task});
  }
  if (snaps.empty()) return;
  const auto live = live_jobs();
  if (!live) return;
  const auto ended = ended_jobs(snaps, *live);
  for (const auto& s : snaps) {
    if (s.task) {
      auto lit = live->find(s.task->id);
      if (lit != live->end() && !slurm::is_final(slurm::phase_of(lit->second.state))) {
        report_live(s, lit->second);
        continue;
      }
    }
    std::optional<slurm::JobInfo> info;
    if (s.task)
      if (auto it = ended.find(s.task->id); it != ended.end()) info = it->second;
    if (info && !slurm::is_final(slurm::phase_of(info->state))) continue;  // e.g. still COMPLETING
    if (!info) info = completion_record(s);
    if (!settled(s, info)) continue;
    if (info && resubmit(s.run_id, *info)) continue;
    conclude(s, info);
  }
}

std::optional<std::map<std::string, slurm::JobInfo>> SlurmExecutor::live_jobs() {
  auto q = run_command({options_.squeue, "-h", "-r", "-n", options_.job_name, "-o", "%i|%T|%r"}, std::chrono::seconds(60));
  if (!q.ok()) {
    Log::warn("slurm: squeue failed (" + q.summary() + "); will retry");
    return std::nullopt;
  }
  std::map<std::string, slurm::JobInfo> live;
  for (auto& j : slurm::parse_squeue(q.out)) live[j.id] = j;
  return live;
}

std::map<std::string, slurm::JobInfo> SlurmExecutor::ended_jobs(const std::vector<Snap>& snaps,
                                                                const std::map<std::string, slurm::JobInfo>& live) {
  std::map<std::string, slurm::JobInfo> final_info;
  std::set<std::string> arrays_to_ask;
  for (const auto& s : snaps) {
    if (!s.task) continue;
    auto it = live.find(s.task->id);
    if (it != live.end() && !slurm::is_final(slurm::phase_of(it->second.state))) continue;
    if (it != live.end()) {
      final_info[s.task->id] = it->second;
    } else if (!s.task->array.empty()) {
      arrays_to_ask.insert(s.task->array);
    }
  }
  for (const auto& a : arrays_to_ask) {
    auto r = run_command({options_.scontrol, "-o", "show", "job", a}, std::chrono::seconds(60));
    if (r.ok())
      for (auto& j : slurm::parse_scontrol(r.out)) final_info.emplace(j.id, j);
  }
  return final_info;
}

void SlurmExecutor::report_live(const Snap& s, const slurm::JobInfo& info) {
  const bool pending = slurm::phase_of(info.state) == slurm::Phase::Pending;
  const std::string& why = info.reason;  // "None" until the scheduler has looked at the job
  sink_.on_waiting(s.run_id, pending, pending && why != "None" ? why : std::string());
  if (!pending) {
    if (auto pr = read_progress(s.dir / "progress.json")) sink_.on_progress(s.run_id, *pr);
  }
  std::lock_guard<std::mutex> g(mu_);
  if (auto it = tracked_.find(s.run_id); it != tracked_.end()) {
    it->second.missing_polls = 0;
    it->second.interrupted_since.reset();
  }
}

std::optional<slurm::JobInfo> SlurmExecutor::completion_record(const Snap& s) {
  // Gone from squeue and scontrol (MinJobAge passed): the job-completion record, if any.
  auto raw = read_file(s.dir / "slurm_raw_id");
  if (!raw) return std::nullopt;
  std::string rid = raw->substr(0, raw->find_first_of("\n "));
  auto r = run_command({options_.sacct, "-c", "-n", "-P", "-j", rid, "-o", "JobID,State,ExitCode"},
                       std::chrono::seconds(60));
  std::optional<slurm::JobInfo> info;
  for (auto& j : slurm::parse_sacct(r.out))
    if (j.id == rid) {
      j.id = s.task ? s.task->id : kUnknownJob;
      info = j;
    }
  return info;
}

bool SlurmExecutor::settled(const Snap& s, const std::optional<slurm::JobInfo>& info) {
  if (!info) {
    int missing = 0;
    {
      std::lock_guard<std::mutex> g(mu_);
      if (auto it = tracked_.find(s.run_id); it != tracked_.end()) missing = ++it->second.missing_polls;
    }
    // No state anywhere: decide by the files after a few polls (a job may show up late).
    return missing >= 3 || s.stage == slurm::Stage::ResultOnly;
  }
  if (s.stage == slurm::Stage::Cancelling || !interrupted_worker(s.dir)) return true;
  // A requeued task passes through a final state (the stopped worker's exit) before Slurm lists it as pending
  // again: act on such a state only once it has lasted kInterruptedGrace.
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> g(mu_);
  auto it = tracked_.find(s.run_id);
  if (it == tracked_.end()) return false;
  if (!it->second.interrupted_since) it->second.interrupted_since = now;
  return now - *it->second.interrupted_since >= kInterruptedGrace;
}

void SlurmExecutor::conclude(const Snap& s, const std::optional<slurm::JobInfo>& info) {
  Tracked copy;
  {
    std::lock_guard<std::mutex> g(mu_);
    auto it = tracked_.find(s.run_id);
    if (it == tracked_.end()) return;
    copy.job = it->second.job;
    copy.dir = it->second.dir;
    copy.stage = it->second.stage;
    copy.task = it->second.task;
    copy.since = it->second.since;
    copy.resubmits = it->second.resubmits;
  }
  ExecutorOutcome outcome = outcome_from_files(copy, info ? &*info : nullptr);
  if (!outcome.has_result && info && slurm::resubmittable(info->state, options_.checkpoint_every_seconds > 0) &&
      copy.resubmits >= options_.max_resubmits)
    outcome.error += copy.resubmits == 0 ? std::string("; not submitted again (--slurm-max-resubmits 0)")
                                         : "; submitted again " + std::to_string(copy.resubmits) +
                                               " times, the limit (--slurm-max-resubmits)";
  drop_final_checkpoint_unless_ok(outcome, worker_extension(options_.final_checkpoints, copy.job));
  finish(s.run_id, std::move(outcome));
}

ExecutorOutcome SlurmExecutor::outcome_from_files(const Tracked& t, const slurm::JobInfo* info) {
  ExecutorOutcome o;
  o.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t.since).count();
  const auto phase = info ? slurm::phase_of(info->state) : slurm::Phase::Unknown;
  std::optional<StoredResult> result;
  std::string result_problem;
  try {
    result = read_stored_result(t.dir, true);
  } catch (const StoredResultError& e) {
    result_problem = e.what();
  }
  if (result) {
    o.wall_seconds = result->fields.value("wall_seconds", o.wall_seconds);
    o.cpu_seconds = result->fields.value("cpu_seconds", 0.0);
  }
  if (t.stage == slurm::Stage::Cancelling) {
    o.has_result = true;
    o.result = {{"status", to_string(RunStatus::Cancelled)}};
    return o;
  }
  const std::optional<RunStatus> status =
      result ? run_status_from_string(result->fields.value("status", std::string())) : std::nullopt;
  // A result the worker finished (ok, or failed with the engine's reason) is authoritative, unless
  // Slurm stopped the worker (TIMEOUT, ...): then the worker wrote "cancelled" and Slurm has the reason.
  if (result && (status == RunStatus::Ok || status == RunStatus::Failed) &&
      (phase == slurm::Phase::Completed || phase == slurm::Phase::Failed || phase == slurm::Phase::Unknown)) {
    o.has_result = true;
    o.result = std::move(result->fields);
    o.bodies = std::move(result->bodies);
    return o;
  }
  if (!result_problem.empty()) {
    o.error = "the worker's result cannot be used: " + result_problem;
    return o;
  }
  slurm::JobInfo fallback{t.task ? t.task->id : kUnknownJob, "", "", ""};
  o.error = slurm::failure_reason(info ? *info : fallback, log_tail(t.dir / "worker.log"));
  return o;
}

bool SlurmExecutor::resubmit(const std::string& run_id, const slurm::JobInfo& info) {
  if (!slurm::resubmittable(info.state, options_.checkpoint_every_seconds > 0)) return false;
  fs::path dir;
  int resubmits = 0;
  {
    std::lock_guard<std::mutex> g(mu_);
    auto it = tracked_.find(run_id);
    if (it == tracked_.end() || !slurm::next_stage(it->second.stage, slurm::StageEvent::Ended) ||
        it->second.resubmits >= options_.max_resubmits)
      return false;
    dir = it->second.dir;
    resubmits = it->second.resubmits + 1;
  }
  // A result the worker finished (ok, or failed with the engine's reason) before Slurm stopped it stands.
  if (const auto status = finished_status(dir); status == RunStatus::Ok || status == RunStatus::Failed) return false;
  // The stopped worker's result ("cancelled") goes before the record says "not submitted", so that a daemon
  // restarting in between submits the run again instead of taking that result for the run's end.
  std::error_code ec;
  for (const char* f : kResultFiles) fs::remove(dir / f, ec);
  fs::remove(dir / "progress.json", ec);
  try {
    support::write_atomically(dir / "slurm.json",
                              nlohmann::json{{"resubmits", resubmits}, {"previous", info.id}}.dump());
  } catch (const std::exception& e) {
    Log::error("run " + run_id + ": cannot record its resubmission (" + e.what() + ")");
    return false;
  }
  std::string old_batch;
  {
    std::lock_guard<std::mutex> g(mu_);
    auto it = tracked_.find(run_id);
    if (it == tracked_.end()) return true;
    Tracked& t = it->second;
    old_batch = t.batch;
    const auto next = slurm::next_stage(t.stage, slurm::StageEvent::Ended);
    if (!next) return false;  // cancelled meanwhile
    t.stage = *next;
    t.resubmits = resubmits;
    t.task.reset();
    t.batch.clear();
    t.missing_polls = 0;
    t.since = std::chrono::steady_clock::now();
    if (unsubmitted_.empty()) first_unsubmitted_ = t.since;
    unsubmitted_.push_back(run_id);
  }
  sink_.on_waiting(run_id, true, "");
  if (!old_batch.empty()) release_batch(old_batch);
  const std::string state = info.state.substr(0, info.state.find_first_of(" +"));
  Log::info("run " + run_id + ": Slurm job " + info.id + " ended in state " + state + "; submitted again (" +
            std::to_string(resubmits) + " of " + std::to_string(options_.max_resubmits) + ") to continue from " +
            (fs::exists(dir / kCheckpointFileName, ec) ? "its checkpoint" : "step 0 (no checkpoint)"));
  cv_.notify_all();
  return true;
}

void SlurmExecutor::release_batch(const std::string& batch) {
  {
    std::lock_guard<std::mutex> g(mu_);
    for (const auto& [id, t] : tracked_)
      if (t.batch == batch) return;
  }
  std::error_code ec;
  fs::remove_all(options_.spool / "batches" / batch, ec);
}

void SlurmExecutor::finish(const std::string& run_id, ExecutorOutcome outcome) {
  fs::path dir;
  std::string batch;
  {
    std::lock_guard<std::mutex> g(mu_);
    auto it = tracked_.find(run_id);
    if (it == tracked_.end()) return;
    dir = it->second.dir;
    batch = it->second.batch;
  }
  sink_.on_finished(run_id, std::move(outcome));  // ingested (one store transaction) before the files go
  std::error_code ec;
  fs::remove_all(dir, ec);
  {
    std::lock_guard<std::mutex> g(mu_);
    tracked_.erase(run_id);
  }
  if (!batch.empty()) release_batch(batch);
}

void SlurmExecutor::cleanup_orphans() {
  std::error_code ec;
  std::set<std::string> present;
  for (const auto& e : fs::directory_iterator(options_.spool / "runs", ec)) {
    const std::string id = e.path().filename().string();
    {
      std::lock_guard<std::mutex> g(mu_);
      if (tracked_.count(id)) {
        present.insert(id);
        continue;
      }
    }
    if (!options_.still_wanted || options_.still_wanted(id)) {
      present.insert(id);  // to be re-attached when the run is claimed
      continue;
    }
    if (auto rec = read_json(e.path() / "slurm.json"); rec && rec->contains("job")) {
      const std::string sid = rec->value("job", std::string());
      auto q = run_command({options_.squeue, "-h", "-j", sid, "-o", "%T"}, std::chrono::seconds(30));
      if (q.ok() && !q.out.empty()) {
        run_command({options_.scancel, sid}, std::chrono::seconds(30));
        Log::info("run " + id + " is no longer wanted: scancel " + sid);
      }
    }
    fs::remove_all(e.path(), ec);
  }
  for (const auto& e : fs::directory_iterator(options_.spool / "batches", ec)) {
    auto list = read_file(e.path() / "runs.list");
    bool used = false;
    if (list) {
      std::istringstream in(*list);
      std::string id;
      while (std::getline(in, id))
        if (present.count(id)) used = true;
    }
    // A batch being written has no runs.list yet: leave young ones alone.
    const auto age = fs::file_time_type::clock::now() - fs::last_write_time(e.path(), ec);
    if (!used && (list || age > std::chrono::minutes(10))) fs::remove_all(e.path(), ec);
  }
}

void SlurmExecutor::shutdown() {
  {
    std::lock_guard<std::mutex> g(mu_);
    if (stopping_ && !thread_.joinable() && tracked_.empty()) return;
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::map<std::string, Tracked> left;
  {
    std::lock_guard<std::mutex> g(mu_);
    left.swap(tracked_);
    unsubmitted_.clear();
  }
  for (auto& [id, t] : left) {
    ExecutorOutcome o;
    if (t.stage == slurm::Stage::Cancelling) {
      o.has_result = true;
      o.result = {{"status", to_string(RunStatus::Cancelled)}};
    } else if (t.stage == slurm::Stage::Waiting) {
      o.error = "daemon shut down before the run was submitted to Slurm";
    } else {
      o.error = "daemon shut down; Slurm job " + (t.task ? t.task->id : std::string(kUnknownJob)) +
                " keeps running and is re-attached at the next start";
    }
    sink_.on_finished(id, std::move(o));
  }
  if (!left.empty()) Log::info("slurm: " + std::to_string(left.size()) + " runs left to Slurm for the next daemon");
}

}  // namespace wetgran::server
