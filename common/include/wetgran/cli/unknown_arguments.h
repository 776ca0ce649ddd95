// Unknown options and commands on a CLI11 command line, found before anything else CLI11 reports: CLI11
// checks required options before extra arguments, so a typo read "--shear-rate is required". Programs set
// allow_extras() on their app (subcommands added later inherit it), parse, and ask unknown_argument()
// first, whether parse() threw a ParseError or not.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace wetgran::cli {

// The first argument the app did not recognise, as a message with the nearest valid name in the
// command's own spelling: "unknown option --shear-rat; did you mean --shear-rate?", "unknown command
// submt; did you mean submit?", "unexpected argument 3 (see wgclient health --help)". nullopt when every
// argument was recognised. `program` is the name the help hint gives ("wgclient", "wgsim fit");
// `extra_commands` are words the program dispatches itself before CLI11 sees them (wgsim's "fit").
std::optional<std::string> unknown_argument(const CLI::App& app, const std::string& program,
                                            const std::vector<std::string>& extra_commands = {});

}  // namespace wetgran::cli
