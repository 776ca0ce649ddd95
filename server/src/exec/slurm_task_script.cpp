#include "exec/slurm_task_script.h"

namespace wetgran::server::slurm {
namespace {

// The text as one word of bash, in single quotes.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

// @RUNS_LIST@, @RUNS_DIR@ and @WGSIM@ stand for the quoted paths. Exit code 97: the run's directory or its
// arguments are missing.
constexpr const char* kTaskScript = R"sh(#!/bin/bash
# wetgran worker: one task of a job array runs one wgsim, with the arguments in its run's worker.args.
run=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" @RUNS_LIST@)
cd @RUNS_DIR@/"$run" || exit 97
echo "${SLURM_JOB_ID}" > slurm_raw_id
mapfile -t args < worker.args || exit 97
exec @WGSIM@ "${args[@]}" 2> worker.log
)sh";

void replace(std::string& text, const std::string& word, const std::string& by) {
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + by.size()))
    text.replace(at, word.size(), by);
}

}  // namespace

std::string task_script(const std::filesystem::path& runs_list, const std::filesystem::path& runs_dir,
                        const std::filesystem::path& wgsim) {
  std::string script = kTaskScript;
  replace(script, "@RUNS_LIST@", shell_quote(runs_list.string()));
  replace(script, "@RUNS_DIR@", shell_quote(runs_dir.string()));
  replace(script, "@WGSIM@", shell_quote(wgsim.string()));
  return script;
}

}  // namespace wetgran::server::slurm
