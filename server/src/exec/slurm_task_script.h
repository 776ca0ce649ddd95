// The batch script of one Slurm job array (DIR/batches/<batch>/task.sh): task i runs the run on line i + 1 of
// the batch's runs.list, `wgsim` with the arguments in that run's worker.args, in its run directory.
#pragma once

#include <filesystem>
#include <string>

namespace wetgran::server::slurm {

std::string task_script(const std::filesystem::path& runs_list, const std::filesystem::path& runs_dir,
                        const std::filesystem::path& wgsim);

}  // namespace wetgran::server::slurm
