// The subcommands of wgclient. Each add_* registers its CLI11 subcommand and returns the function
// that runs it once the command line is parsed; the return value is the exit code (exit_codes.h).
#pragma once

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

#include "context.h"

namespace wgclient {

using Runner = std::function<int(Context&)>;

struct Command {
  CLI::App* app;
  Runner run;
};

Command add_submit(CLI::App& app);
Command add_sweep(CLI::App& app);
Command add_status(CLI::App& app);
Command add_fetch(CLI::App& app);
Command add_export(CLI::App& app);
Command add_fit(CLI::App& app);
Command add_bands(CLI::App& app);
Command add_critical(CLI::App& app);      // critical.cpp
Command add_universality(CLI::App& app);  // critical.cpp
Command add_yield(CLI::App& app);         // yield.cpp
Command add_cancel(CLI::App& app);
Command add_list(CLI::App& app);
Command add_retry(CLI::App& app);
Command add_extend(CLI::App& app);
Command add_health(CLI::App& app);
Command add_study(CLI::App& app);  // study.cpp
Command add_cite(CLI::App& app);

std::vector<Command> add_all_commands(CLI::App& app);

}  // namespace wgclient
