#include "exec/worker_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "wetgran/exit_codes.h"
#include "wetgran/run/run_result.h"
#include "wetgran/sanitizers.h"
#include "wetgran/support/atomic_file.h"
#include "wetgran/support/number_text.h"
#include "wetgran/support/cpu_clock.h"
#include "exec/worker_files.h"
#include "exec/worker_program.h"

extern char** environ;

namespace wetgran::server {

namespace fs = std::filesystem;

namespace {

std::string signal_text(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  return "signal " + std::to_string(sig) + (abbrev ? " (SIG" + std::string(abbrev) + ")" : std::string());
}

std::string mib(std::uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f s", std::ceil(s));
  return buf;
}

// The error of a disk that takes no more writes (ENOSPC, EDQUOT, EROFS, EFBIG) that a worker's last message
// names, as strerror words it; nullptr when it names none.
const char* storage_fault_in(const std::string& text) {
  for (int err : {ENOSPC, EDQUOT, EROFS, EFBIG})
    if (text.find(std::strerror(err)) != std::string::npos) return std::strerror(err);
  return nullptr;
}

std::string work_dir_fault(const std::string& why) { return "the work directory cannot be written (" + why + ")"; }

bool mentions_allocation_failure(const std::string& text) {
  return text.find("bad_alloc") != std::string::npos || text.find("Cannot allocate memory") != std::string::npos ||
         text.find("cannot allocate") != std::string::npos;
}

}  // namespace

std::vector<std::string> worker_checkpoint_args(double every_seconds) {
  if (every_seconds <= 0) return {};
  return {"--checkpoint", kCheckpointFileName, "--resume", kCheckpointFileName, "--checkpoint-every",
          support::exact_number(every_seconds)};
}

WorkerExtension worker_extension(const fs::path& final_checkpoints, const ExecutorJob& job) {
  WorkerExtension extension;
  if (final_checkpoints.empty()) return extension;
  extension.final_checkpoint = final_checkpoint_path(final_checkpoints, job.run_id);
  if (job.parent) {
    extension.parent_checkpoint = final_checkpoint_path(final_checkpoints, job.parent->id);
    extension.parent_params = to_json(job.parent->spec);
  }
  return extension;
}

std::vector<std::string> worker_args(double checkpoint_every_seconds, const WorkerExtension& extension) {
  std::vector<std::string> args = {"--job", "job.json", "--out", kResultFile, "--ingest-files", "--progress-file",
                                   "progress.json", "--quiet"};
  for (auto& a : worker_checkpoint_args(checkpoint_every_seconds)) args.push_back(std::move(a));
  if (!extension.final_checkpoint.empty()) {
    args.push_back("--final-checkpoint");
    args.push_back(extension.final_checkpoint.string());
  }
  if (!extension.parent_checkpoint.empty()) {
    for (std::string a : {"--parent-job", "parent.json", "--continue-from"}) args.push_back(a);
    args.push_back(extension.parent_checkpoint.string());
  }
  return args;
}

void write_worker_inputs(const fs::path& dir, const nlohmann::json& job, const WorkerExtension& extension) {
  support::write_atomically(dir / "job.json", job.dump());
  if (!extension.parent_checkpoint.empty())
    support::write_atomically(dir / "parent.json", extension.parent_params.dump());
}

void drop_final_checkpoint_unless_ok(const ExecutorOutcome& outcome, const WorkerExtension& extension) {
  const bool ok = outcome.has_result && outcome.result.value("status", std::string()) == to_string(RunStatus::Ok);
  if (ok || extension.final_checkpoint.empty()) return;
  std::error_code ec;
  fs::remove(extension.final_checkpoint, ec);
}

bool clear_run_dir_but_checkpoint(const fs::path& dir) {
  std::error_code ec;
  bool has_checkpoint = false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename() == kCheckpointFileName) has_checkpoint = true;
    else fs::remove_all(e.path(), ec);
  }
  return has_checkpoint;
}

ExecutorOutcome outcome_of(WorkerExit& e, const WorkerLimits& limits) {
  ExecutorOutcome o;
  o.cpu_seconds = e.cpu_seconds;
  const int st = e.wait_status;
  if (WIFEXITED(st) && e.result) {
    o.has_result = true;  // the worker ended by itself and said how (also when a kill came too late)
    o.result = std::move(e.result->fields);
    o.bodies = std::move(e.result->bodies);
    return o;
  }
  if (WIFEXITED(st) && !e.result_problem.empty()) {
    o.error = "the worker's result cannot be used: " + e.result_problem;
    return o;
  }
  if (e.killed_by_us) {
    // Stopped on purpose (cancel, shutdown): the run queue decides what that means for the run.
    o.has_result = true;
    o.result = {{"status", to_string(RunStatus::Cancelled)}};
    return o;
  }
  const std::string worker = e.log_tail.empty() ? std::string() : "; worker: " + e.log_tail;
  const int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  // Faults of this machine, not of the run: the run is computed again once they are gone.
  if (code == 127) {
    o.worker_fault = "the worker program cannot be started";
  } else if (WIFSIGNALED(st) && WTERMSIG(st) == SIGXFSZ) {
    o.worker_fault = work_dir_fault("a file-size limit stops the worker's writes");
  } else if (const char* disk = code > 0 && code != kExitUsage ? storage_fault_in(e.log_tail) : nullptr) {
    o.worker_fault = work_dir_fault(disk);
  }
  if (!o.worker_fault.empty()) {
    o.error = o.worker_fault + worker;
    return o;
  }
  if (WIFSIGNALED(st)) {
    const int sig = WTERMSIG(st);
    if (sig == SIGXCPU || (sig == SIGKILL && limits.cpu_seconds > 0 && e.cpu_seconds >= std::ceil(limits.cpu_seconds)))
      o.error = "exceeded the CPU-time limit of " + seconds_text(limits.cpu_seconds) + " (worker killed by " +
                signal_text(sig) + ")";
    else
      o.error = "worker killed by " + signal_text(sig) + worker;
    return o;
  }
  if (limits.memory_bytes > 0 && mentions_allocation_failure(e.log_tail))
    o.error = "exceeded the memory limit of " + mib(limits.memory_bytes) + worker;
  else if (code == kExitUsage)
    o.error = "invalid parameters" + (e.log_tail.empty() ? std::string() : ": " + e.log_tail);
  else
    o.error = "worker exited with code " + std::to_string(code) + " without a result" + worker;
  return o;
}

WorkerProcess::WorkerProcess(const fs::path& wgsim, const fs::path& dir, const nlohmann::json& job,
                             const WorkerLimits& limits, double checkpoint_every_seconds,
                             const WorkerExtension& extension)
    : dir_(dir) {
  if (auto why = worker_program_problem(wgsim)) throw WorkerStartError("the worker program cannot be executed", *why);
  // What an earlier attempt left goes, except its checkpoint, which this attempt continues from.
  clear_run_dir_but_checkpoint(dir_);
  try {
    fs::create_directories(dir_);
    write_worker_inputs(dir_, job, extension);
  } catch (const fs::filesystem_error& e) {
    discard_inputs();
    throw WorkerStartError(work_dir_fault(e.code().message()), e.what());
  } catch (const std::exception& e) {
    discard_inputs();
    // write_atomically says "cannot write FILE (reason)": the reason is what the health report shows.
    const std::string what = e.what();
    const auto open = what.rfind(" ("), close = what.rfind(')');
    const bool has_reason = open != std::string::npos && close == what.size() - 1;
    const std::string why = has_reason ? what.substr(open + 2, close - open - 2) : std::string("a write failed");
    throw WorkerStartError(work_dir_fault(why), what);
  }

  // Everything the child needs is prepared here: between fork and exec only async-signal-safe calls.
  const std::string program = wgsim.string(), dir_text = dir_.string(), log = (dir_ / "worker.log").string();
  std::vector<std::string> args = {program};
  for (auto& a : worker_args(checkpoint_every_seconds, extension)) args.push_back(std::move(a));
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  rlimit as{RLIM_INFINITY, RLIM_INFINITY}, cpu{RLIM_INFINITY, RLIM_INFINITY};
  // AddressSanitizer reserves terabytes of shadow address space at start: a sanitized worker cannot run
  // under an address-space limit, so sanitizer builds leave it out (the CPU-time limit stays).
  if (limits.memory_bytes > 0 && !wetgran::kAddressSanitizer) as.rlim_cur = as.rlim_max = limits.memory_bytes;
  if (limits.cpu_seconds > 0) {
    cpu.rlim_cur = static_cast<rlim_t>(std::ceil(limits.cpu_seconds));
    cpu.rlim_max = cpu.rlim_cur + 2;  // SIGXCPU at the soft limit, SIGKILL two seconds later
  }
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) {
    const std::string why = std::strerror(errno);
    discard_inputs();
    throw WorkerStartError("a worker process cannot be started (" + why + ")", "fork: " + why);
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || ::dup2(in, STDIN_FILENO) < 0 || ::dup2(out, STDOUT_FILENO) < 0 ||
        ::dup2(out, STDERR_FILENO) < 0)
      ::_exit(127);
    ::syscall(SYS_close_range, 3U, ~0U, 0U);  // the daemon's sockets and store stay with the daemon
    if (::chdir(dir_text.c_str()) != 0) ::_exit(127);
    ::setrlimit(RLIMIT_AS, &as);
    ::setrlimit(RLIMIT_CPU, &cpu);
    ::execve(program.c_str(), argv.data(), environ);
    ::_exit(127);
  }
  pid_ = pid;
  ::setpgid(pid_, pid_);  // also from the parent, so kill() reaches the group even before the child ran
}

WorkerProcess::~WorkerProcess() {
  if (!reaped_) {
    kill();
    while (!wait(std::chrono::milliseconds(1000))) {
    }
  }
  std::error_code ec;
  if (!keep_checkpoint_ || !clear_run_dir_but_checkpoint(dir_)) fs::remove_all(dir_, ec);
}

void WorkerProcess::discard_inputs() const {
  // A checkpoint of an earlier attempt stays for the next one; what this attempt wrote goes.
  std::error_code ec;
  if (!clear_run_dir_but_checkpoint(dir_)) fs::remove_all(dir_, ec);
}

bool WorkerProcess::wait(std::chrono::milliseconds timeout) {
  if (reaped_) return true;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int status = 0;
    rusage ru{};
    const pid_t r = ::wait4(pid_, &status, WNOHANG, &ru);
    if (r == pid_ || (r < 0 && errno == ECHILD)) {
      reaped_ = true;
      exit_.wait_status = status;
      exit_.cpu_seconds = support::cpu_seconds(ru);
      try {
        exit_.result = read_stored_result(dir_, true);
      } catch (const StoredResultError& e) {
        exit_.result_problem = e.what();
      }
      exit_.log_tail = log_tail(dir_ / "worker.log");
      return true;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(deadline - now,
                                                                               std::chrono::milliseconds(20)));
  }
}

void WorkerProcess::kill() {
  if (reaped_) return;
  exit_.killed_by_us = true;
  ::kill(-pid_, SIGKILL);
  ::kill(pid_, SIGKILL);
}

void WorkerProcess::terminate() {
  if (reaped_) return;
  exit_.killed_by_us = true;
  ::kill(-pid_, SIGTERM);
  ::kill(pid_, SIGTERM);
}

std::optional<Progress> WorkerProcess::progress() const { return read_progress(dir_ / "progress.json"); }

}  // namespace wetgran::server
