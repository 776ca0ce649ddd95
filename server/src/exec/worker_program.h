// The worker program (wgserverd --wgsim): whether it can be run at all. The daemon checks it when it starts
// (and refuses to start without one), and each local worker before it is started (it may be removed later).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace wetgran::server {

// Why `program` cannot be executed, or nullopt when it can: a path with a '/' must be an executable regular
// file; a bare name must be one in a directory of PATH. The text names the program as given.
std::optional<std::string> worker_program_problem(const std::filesystem::path& program);

}  // namespace wetgran::server
